// Exact projection (the paper's doPr): the time point of the exact driver
// (exact_driver.hpp): its roots, their expansion into a graph of merged
// configurations (or the replay of their summaries), and the propagation of
// weights through it in topological order. docs/architecture.md, "Exact
// projection".
#include "projection/exact.hpp"

#include <algorithm>
#include <fstream>
#include <string>
#include <type_traits>

#include "projection/exact_driver.hpp"

namespace pg::projection {

uint64_t peak_rss_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6));
  return 0;
}

namespace detail {

using semantics::RuntimeError;
using support::Rational;
using support::weight_from;

template <class W, class Wd>
ExactDriver<W, Wd>::ExactDriver(Stepper& st, const std::vector<Start>& starts, const Limits& lim, Collection* shared)
    : st_(st),
      lim_(lim),
      shared_(shared),
      t0_(std::chrono::steady_clock::now()),
      weigh_(lim.max_configs.has_value()),
      track_steps_(lim.max_steps.has_value()),
      own_(!shared && st.collectable(), lim.collect_min, st),
      gc_(shared ? *shared : own_),
      summaries_(st.summarizable() && gc_.on() && !track_steps_ && !lim.explain, st.summary_tally) {
  out_.explained = lim.explain;
  for (auto& s : starts) {
    auto [e, fresh] = agenda_.at(s.c.s->start).emplace(s.c, s.c.s->start, weight_from<W>(s.w));
    if (!fresh) e->second += weight_from<W>(s.w), ++out_.stats.merges;
    else ++live_agenda_, extra_agenda_ += extra(s.c.prog);
  }
  // (every time a resolution can hold at: they hold within 2|now| + 2)
  wide_.lo = Num(-(int64_t{1} << 62));
  wide_.hi = Num(int64_t{1} << 62);
}

template <class W, class Wd>
Outcome<W> ExactDriver<W, Wd>::run() {
  try {
    auto last_report = t0_;
    uint64_t tick = 0;
    while (!agenda_.empty()) {
      if (gc_.due(live_agenda_)) collect();
      if (lim_.on_progress && (++tick & 255) == 0) {
        auto t = std::chrono::steady_clock::now();
        if (t - last_report > std::chrono::seconds(2)) {
          last_report = t;
          lim_.on_progress(agenda_.front(), live_agenda_, std::chrono::duration<double>(t - t0_).count());
        }
      }
      now_ = agenda_.pop(bucket_);
      live_agenda_ -= bucket_.size();
      if (weigh_)
        for (auto& [c, w] : bucket_) extra_agenda_ -= extra(bucket_.prog(c));
      extra_nodes_ = 0;
      if (!replay_single()) time_point();
      bucket_.clear();
    }
    final_collection();
  } catch (const RuntimeError& e) {
    out_.error = true;
    out_.error_loc = e.loc;
    out_.error_message = e.message;
  }
  finish_stats(out_.stats, t0_, !shared_);
  return std::move(out_);
}

template <class W, class Wd>
void ExactDriver<W, Wd>::collect() {
  carry_.ok = false;
  nodes_.clear();
  index_.clear();
  wides_.clear();
  agenda_.for_each([&](Bucket& b) { b.mark(gc_); });
  for (auto& e : out_.finals) gc_.mark(e.s);
  for (auto& e : out_.blockeds) gc_.mark(e.s);
  for (auto& e : out_.stuck_ends) gc_.mark(e.at);
  for (auto& e : out_.cut_ends) gc_.mark(e.at);
  summaries_.mark();
  out_.stats.collected += gc_.sweep(st_);
  ++out_.stats.collections;
}

template <class W, class Wd>
void ExactDriver<W, Wd>::final_collection() {
  // A last collection, so that what the projection left behind does not
  // become permanent when the scope closes: only the end states survive.
  // (A shared scope stays open: its owner collects.)
  if (gc_.on() && !shared_) {
    nodes_.clear();
    index_.clear();
    wides_.clear();
    for (auto& e : out_.finals) gc_.mark(e.s);
    for (auto& e : out_.blockeds) gc_.mark(e.s);
    for (auto& e : out_.stuck_ends) gc_.mark(e.at);
    for (auto& e : out_.cut_ends) gc_.mark(e.at);
    out_.stats.collected += gc_.sweep(st_);
    ++out_.stats.collections;
  }
}

template <class W, class Wd>
bool ExactDriver<W, Wd>::replay_single() {
  if (bucket_.size() != 1 || !summaries_.on() || weigh_ || lim_.rebuild_order) return false;
  // One root whose summary holds now (the coin loop's every time point):
  // its replay needs no index (the summary's nodes are distinct
  // configurations, each reached first through one edge) and its nodes are
  // already in topological order.
  auto& [k, w] = bucket_.entries()[0];
  const bool compact = !Wd::is_wide(k) && bucket_.at_time(now_);
  const Summary<W>* sm = compact ? summaries_.find(Wd::compact_prog(k), Wd::compact_fl(k), now_) : nullptr;
  if (!sm) return false;
  carry_.ok = false;
  replay_alone(*sm, Wd::compact_fl(k), w);
  return true;
}

template <class W, class Wd>
void ExactDriver<W, Wd>::replay_alone(const Summary<W>& sm, semantics::Fluents rf, const W& rw) {
  const size_t nl = sm.nodes.size();
  fw_.assign(nl, W{});
  ff_.assign(nl, nullptr);
  ++out_.stats.configurations;
  fw_[0] += rw;
  ff_[0] = rf;
  for (size_t li = 0; li < nl; ++li) {
    const auto& L = sm.nodes[li];
    if (L.kind == Resolution::Step) {
      for (int k = 0; k < L.n; ++k) {
        const size_t ci = static_cast<size_t>(L.child[k]);
        ++out_.stats.transitions;
        if (ff_[ci]) {
          ++out_.stats.merges;
          continue;
        }
        ff_[ci] = sm.nodes[ci].fl;
        ++out_.stats.configurations;
      }
    }
  }
  ++out_.stats.replayed;
  if (nl + live_agenda_ > out_.stats.peak_configurations) {
    out_.stats.peak_configurations = nl + live_agenda_;
    out_.stats.peak_config_bytes = held_bytes();
  }
  for (size_t li = 0; li < nl; ++li) {
    const W& nw = fw_[li];
    if (support::is_zero(nw)) continue;
    const auto& L = sm.nodes[li];
    switch (static_cast<Resolution::Kind>(L.kind)) {
      case Resolution::Final:
        out_.final += nw;
        add_end(out_.finals, fidx_, Config{L.at_prog, semantics::state_at(ff_[li], now_), nullptr, 0}, nw);
        break;
      case Resolution::Blocked:
        out_.blocked += nw;
        add_end(out_.blockeds, bidx_, Config{L.at_prog, semantics::state_at(ff_[li], now_), nullptr, 0}, nw);
        break;
      case Resolution::Jump: {
        ++out_.stats.transitions;
        const auto& J = sm.wakes[static_cast<size_t>(L.child[0])];
        Num t = J.time_c.is_zero() ? J.time_k : J.time_c == Num(1) ? now_ + J.time_k : J.time_c * now_ + J.time_k;
        if (lim_.horizon && *lim_.horizon < t) {
          out_.cut += nw;
          break;
        }
        auto [e, fresh] = agenda_.at(t).emplace(wides_, Wd::make(L.at_prog, ff_[li], t), t, nw);
        if (!fresh) {
          e->second += nw;
          ++out_.stats.merges;
        } else {
          ++live_agenda_;
        }
        break;
      }
      case Resolution::Step:
        for (int k = 0; k < L.n; ++k) {
          W& cw = fw_[static_cast<size_t>(L.child[k])];
          if constexpr (std::is_same_v<W, double>) support::add_product(cw, nw, L.p[k]);
          else support::add_product(cw, nw, weight_from<W>(L.p[k]));
        }
        break;
      case Resolution::Error:
        break;
    }
  }
}

template <class W, class Wd>
void ExactDriver<W, Wd>::time_point() {
  keep_tc_ = summaries_.on();  // (for the whole time point: a store may turn summaries off)
  noted_.clear();
  sort_roots();
  // The last time point's graph carried over, or a new one.
  carried_ = false;
  absent_ = 0;
  if constexpr (std::is_same_v<Wd, Wides>) may_carry();
  first_root_ = carried_ ? carry_.nroots - absent_ : 0;  // the roots expanded or replayed here
  first_node_ = carried_ ? nodes_.size() : 0;            // the nodes made here
  first_end_ = carried_ ? ends_.size() : 0;
  if (!carried_) new_graph();
  reached_later_ = false;
  carry_.ok = false;
  configurations0_ = out_.stats.configurations;
  merges0_ = out_.stats.merges;
  transitions0_ = out_.stats.transitions;
  epoch0_ = summaries_.epoch();
  if (carried_) take_carried();
  else add_roots();
  // Roots whose summary holds now are replayed instead of expanded.
  hit_.assign(nroots_, nullptr);
  bool all_hit = summaries_.on();  // then no root is expanded, and none is summarised
  if (summaries_.on())
    for (size_t r = first_root_; r < nroots_; ++r) {
      const Key& c = index_.at(static_cast<size_t>(root_nodes_[r]));
      if (!Wd::is_wide(c)) hit_[r] = summaries_.find(Wd::compact_prog(c), Wd::compact_fl(c), now_);
      all_hit = all_hit && hit_[r];
    }
  seg_at_.assign(nroots_ + 1, 0);
  seg_lo_.assign(nroots_, 0);
  on_own_.assign(nroots_, 0);
  // Depth-first expansion; a back edge is a loop that makes no progress in time.
  // With summaries: the interval over which each root's expansion is the
  // same (every resolution in it, and those of earlier roots where it
  // joins their expansion), and whether it is.
  track_valid_ = summaries_.on() && !all_hit;
  if (track_valid_) {
    // (racc[r] is set when root r is expanded, and read only for an
    // expanded root: coin heads replays all but one of t + 1 roots)
    if (racc_.size() < nroots_) racc_.resize(nroots_, wide_);
    rok_.assign(nroots_, 0);
  }
  before_acc_ = carried_ ? carry_.acc : wide_;
  before_ok_ = true;
  // a replay reached a root taken later: the post-order is rebuilt
  reorder_ = lim_.rebuild_order || (carried_ && (absent_ ? reached_later_ : carry_.reorder));
  for (size_t r = first_root_; r < nroots_; ++r) {
    const size_t rn = static_cast<size_t>(root_nodes_[r]);
    seg_at_[r] = static_cast<uint32_t>(order_.size());
    if (nodes_[rn].colour) continue;
    if (hit_[r]) replay_root(r, *hit_[r]);
    else expand_root(r);
  }
  if (reorder_) rebuild_order();
  if (keep_tc_ && track_valid_ && summaries_.on()) store_summaries();
  decide_carry();
  if (nodes_.size() - holes_ + live_agenda_ > out_.stats.peak_configurations) {
    out_.stats.peak_configurations = nodes_.size() - holes_ + live_agenda_;
    out_.stats.peak_config_bytes = held_bytes();
  }
  propagate();
  for (auto& [i, note] : noted_)
    if (!support::is_zero(nodes_[static_cast<size_t>(i)].w)) add_note(out_.notes, nidx_, note, nodes_[static_cast<size_t>(i)].w);
  if (carry_.ok) prepare_carry();
}

template <class W, class Wd>
void ExactDriver<W, Wd>::sort_roots() {
  auto& roots = bucket_.entries();
  bool any_aux = false;
  for (auto& e : roots) any_aux = any_aux || (Wd::is_wide(e.first) && bucket_.config(e.first).aux);
  if (roots.size() > 1 && any_aux) {
    std::sort(roots.begin(), roots.end(), [this](auto& ea, auto& eb) {
      const Config a = bucket_.config(ea.first), b = bucket_.config(eb.first);
      if (a.prog->id != b.prog->id) return a.prog->id < b.prog->id;
      const uint64_t ia = Wd::order_id(ea.first), ib = Wd::order_id(eb.first);
      if (ia != ib) return ia < ib;
      if (a.aux != b.aux) return st_.aux_order(a.aux) < st_.aux_order(b.aux);
      return a.steps < b.steps;
    });
  } else if (roots.size() > 1) {
    // The same order (the roots are distinct, so the keys are), sorted
    // on keys read once instead of through two pointers per comparison.
    sort_keys_.clear();
    bool one_key = true;  // one program and no step counts: the ids alone order them (they differ)
    for (size_t i = 0; i < roots.size(); ++i) {
      const Key& k = roots[i].first;
      sort_keys_.push_back(RootKey{bucket_.prog(k)->id, Wd::order_id(k), Wd::is_wide(k) ? bucket_.config(k).steps : 0,
                                  static_cast<uint32_t>(i)});
      one_key = one_key && sort_keys_.back().prog == sort_keys_[0].prog && sort_keys_.back().steps == 0;
    }
    if (one_key)
      std::sort(sort_keys_.begin(), sort_keys_.end(), [](const RootKey& a, const RootKey& b) { return a.s < b.s; });
    else
      std::sort(sort_keys_.begin(), sort_keys_.end(), [](const RootKey& a, const RootKey& b) {
        if (a.prog != b.prog) return a.prog < b.prog;
        if (a.s != b.s) return a.s < b.s;
        return a.steps < b.steps;
      });
    sorted_roots_.clear();
    for (auto& k : sort_keys_) sorted_roots_.push_back(std::move(roots[k.idx]));
    std::move(sorted_roots_.begin(), sorted_roots_.end(), roots.begin());  // (a swap would trade capacities)
  }
}

template <class W, class Wd>
void ExactDriver<W, Wd>::new_graph() {
  nodes_.clear();
  ends_.clear();
  end_tc_.clear();
  index_.clear();
  wides_.clear();
  probs_.clear();
  order_.clear();
  root_nodes_.clear();
  holes_ = 0;
}

template <class W, class Wd>
void ExactDriver<W, Wd>::add_roots() {
  auto& roots = bucket_.entries();
  for (auto& [c, w] : roots) {
    int i = get(Wd::is_wide(c) || !bucket_.at_time(now_) ? wides_.key(bucket_.config(c), now_) : c);
    nodes_[static_cast<size_t>(i)].w += w;
  }
  nroots_ = nodes_.size();
  for (size_t r = 0; r < nroots_; ++r) root_nodes_.push_back(static_cast<int>(r));
}

template <class W, class Wd>
void ExactDriver<W, Wd>::replay_root(size_t r, const Summary<W>& sm) {
  // A replay: the summarised root's sub-graph goes through the index as the
  // expansion would add it (the same configurations, transitions and
  // merges; a configuration found there already is not expanded again),
  // each node complete, so that weights propagate through it as through
  // expanded ones.
  const size_t rn = static_cast<size_t>(root_nodes_[r]);
  const size_t nl = sm.nodes.size();
  if (lg_.size() < nl) {
    lg_.resize(nl);
    reached_fresh_.resize(nl);
  }
  std::fill_n(lg_.begin(), nl, -1);  // (not assign: an out-of-line call per root)
  std::fill_n(reached_fresh_.begin(), nl, uint8_t{0});
  lg_[0] = static_cast<int>(rn);
  reached_fresh_[0] = 1;
  nodes_[rn].colour = 2;
  on_own_[r] = 1;
  for (size_t li = 0; li < nl; ++li) {
    if (!reached_fresh_[li]) continue;
    const auto& L = sm.nodes[li];
    const size_t g = static_cast<size_t>(lg_[li]);
    nodes_[g].kind = L.kind;
    if (L.kind == Resolution::Step) {
      nodes_[g].n = L.n;
      nodes_[g].depth_or_p = probs_.add(L.p[0], L.p[1]);
      for (int k = 0; k < L.n; ++k) {
        const size_t c = static_cast<size_t>(L.child[k]);
        const auto& C = sm.nodes[c];
        const size_t before = nodes_.size();
        int j = std::is_same_v<Wd, Wides> ? get(Wd::make(C.prog, C.fl, now_), C.h) : get(Wd::make(C.prog, C.fl, now_));
        ++out_.stats.transitions;
        nodes_[g].child_idx[k] = j;
        lg_[c] = j;
        if (static_cast<size_t>(j) == before) {
          reached_fresh_[c] = 1;
          nodes_[static_cast<size_t>(j)].colour = 2;
        } else if (nodes_[static_cast<size_t>(j)].colour == 0) {
          // A root not taken yet: it is expanded or replayed in its
          // turn, after this node is in the post-order.
          reorder_ = true;
        }
      }
    } else {
      nodes_[g].end() = static_cast<int>(ends_.size());
      const semantics::Fluents lf = Wd::compact_fl(index_.at(g));
      if (L.kind == Resolution::Jump) {
        const auto& J = sm.wakes[static_cast<size_t>(L.child[0])];
        Num t = J.time_c.is_zero() ? J.time_k : J.time_c == Num(1) ? now_ + J.time_k : J.time_c * now_ + J.time_k;
        Key at = Wd::make(L.at_prog, lf, t);
        ends_.push_back(End{std::move(at), std::move(t)});
        end_tc_.push_back(J.time_c);
      } else {
        ends_.push_back(End{Wd::make(L.at_prog, lf, now_), now_});
        end_tc_.emplace_back();
      }
    }
    if (lim_.max_configs && nodes_.size() + live_agenda_ + extra_nodes_ + extra_agenda_ > *lim_.max_configs)
      throw RuntimeError{{}, "more than " + std::to_string(*lim_.max_configs) +
                                 " configurations are live (--max-configs); projection stopped"};
  }
  // Post-order: a node after everything below it.
  for (size_t li = nl; li-- > 0;)
    if (reached_fresh_[li]) order_.push_back(lg_[li]);
  ++out_.stats.replayed;
  if (track_valid_) before_acc_.intersect(sm.valid);  // (rok[r] stays 0: a replayed root is not stored again)
}

template <class W, class Wd>
void ExactDriver<W, Wd>::expand_root(size_t r) {
  // Depth-first; a back edge is a loop that makes no progress in time.
  const size_t rn = static_cast<size_t>(root_nodes_[r]);
  const size_t dfs_start = nodes_.size();
  seg_lo_[r] = static_cast<uint32_t>(dfs_start);
  bool joins = false, reuse_ok = summaries_.on();
  if (track_valid_) racc_[r] = wide_;
  stack_.push_back(static_cast<int>(rn));
  while (!stack_.empty()) {
    int i = stack_.back();
    auto& n = nodes_[static_cast<size_t>(i)];
    if (n.colour == 0) {
      n.colour = 1;
      // A compact configuration is resolved from its fluent part: a
      // cache's answer then makes no state (Resolution::at_fl).
      const Key ik = index_.at(static_cast<size_t>(i));  // (a copy: get() below may move the index)
      const bool by_fl = std::is_same_v<Wd, Wides> && !Wd::is_wide(ik);
      const Config key = by_fl ? Config{Wd::compact_prog(ik), nullptr, nullptr, 0} : wides_.config(ik, now_);
      Resolution res = by_fl ? st_.resolve_fl(key.prog, Wd::compact_fl(ik), now_) : st_.resolve(key);
      const bool lazy = res.at_fl != nullptr;
      // Where the resolution ends (final, blocked, jumped, cut), keyed
      // relative to that time.
      auto end_of = [&]() {
        if (!lazy) return End{wides_.key(res.at, res.at.s->start), res.at.s->start};
        Num te = res.kind == Resolution::Jump ? res.time : now_;
        Key at = Wd::make(res.at.prog, res.at_fl, te);
        return End{std::move(at), std::move(te)};
      };
      if (res.kind == Resolution::Error) throw std::move(*res.error);
      Num time_c;
      if (reuse_ok && !st_.last_reuse(racc_[r], time_c)) reuse_ok = false;
      for (uint32_t note : res.notes) noted_.push_back({i, note});
      uint32_t steps = key.steps;
      bool cut = res.kind == Resolution::Step && track_steps_ && steps >= *lim_.max_steps;
      nodes_[static_cast<size_t>(i)].cut = cut;
      if (res.kind == Resolution::Step && !cut) {
        const uint32_t depth = nodes_[static_cast<size_t>(i)].depth_or_p + 1;
        if (!track_steps_ && depth > semantics::kMaxInstantSteps)
          throw semantics::no_progress(st_.engine(), semantics::NoProgress::TooManySteps,
                                       st_.absolute(res.at.prog, now_), now_);
        for (int k = 0; k < res.n; ++k) {
          int j;
          if (lazy) {
            j = get(Wd::make(res.ch[k].c.prog, res.ch_fl[k], now_));  // (compact: no steps)
          } else {
            Config c = res.ch[k].c;
            c.steps = track_steps_ ? steps + 1 : 0;
            j = get(wides_.key(c, now_));
          }
          nodes_[static_cast<size_t>(i)].child_idx[k] = j;
          ++out_.stats.transitions;
          auto& cn = nodes_[static_cast<size_t>(j)];
          if (cn.colour == 1)  // on the stack: the configuration recurs at this time point
            throw semantics::no_progress(st_.engine(), semantics::NoProgress::Recurs,
                                         st_.absolute(wides_.prog(index_.at(static_cast<size_t>(j))), now_), now_);
          if (cn.colour == 0) {
            cn.depth_or_p = depth;
            stack_.push_back(j);
          } else if (static_cast<size_t>(j) < dfs_start) {
            joins = true;  // expanded from an earlier root
          }
        }
      }
      auto& nd = nodes_[static_cast<size_t>(i)];
      nd.kind = static_cast<uint8_t>(res.kind);
      if (res.kind == Resolution::Step) {
        nd.n = static_cast<uint8_t>(res.n);
        typename Probs<W>::P p[2]{};
        for (int k = 0; k < res.n; ++k) {
          if constexpr (std::is_same_v<W, double>) p[k] = weight_from<W>(res.ch[k].p);
          else p[k] = res.ch[k].p;
        }
        nd.depth_or_p = probs_.add(p[0], p[1]);
      } else {
        nd.end() = static_cast<int>(ends_.size());
        ends_.push_back(end_of());
        if (keep_tc_) end_tc_.push_back(std::move(time_c));
      }
      if (cut && lim_.explain) {  // where the run is when --max-steps cuts it
        nd.end() = static_cast<int>(ends_.size());
        ends_.push_back(end_of());
        if (keep_tc_) end_tc_.emplace_back();
      }
      if (lim_.max_configs && nodes_.size() + live_agenda_ + extra_nodes_ + extra_agenda_ > *lim_.max_configs)
        throw RuntimeError{{}, "more than " + std::to_string(*lim_.max_configs) +
                                   " configurations are live (--max-configs); projection stopped"};
    } else {
      if (n.colour == 1) {
        n.colour = 2;
        order_.push_back(i);
      }
      stack_.pop_back();
    }
  }
  if (summaries_.on()) {
    if (joins) {
      racc_[r].intersect(before_acc_);
      reuse_ok = reuse_ok && before_ok_;
    }
    rok_[r] = reuse_ok;
    before_acc_.intersect(racc_[r]);
    before_ok_ = before_ok_ && reuse_ok;
  }
}

template <class W, class Wd>
void ExactDriver<W, Wd>::rebuild_order() {
  // (over every node's children: every node is below a root)
  if (stamp_.size() < nodes_.size()) stamp_.resize(nodes_.size(), 0);
  ++stamp_gen_;
  order_.clear();
  for (size_t r = 0; r < nroots_; ++r) {
    const size_t rn = static_cast<size_t>(root_nodes_[r]);
    if (stamp_[rn] == stamp_gen_) continue;
    stamp_[rn] = stamp_gen_;
    post_order(rn, order_);
  }
}

template <class W, class Wd>
void ExactDriver<W, Wd>::propagate() {
  // In topological order (reverse post-order).
  Bucket* next_b = nullptr;  // the bucket of time next_t
  Num next_t;
  for (size_t oi = order_.size(); oi-- > 0;) {
    auto& n = nodes_[static_cast<size_t>(order_[oi])];
    if (support::is_zero(n.w)) continue;
    if (n.cut) {
      out_.cut += n.w;
      if (lim_.explain) out_.cut_ends.push_back(EndConfig<W>{shown(end_config(n)), n.w, false, now_});
      continue;
    }
    switch (static_cast<Resolution::Kind>(n.kind)) {
      case Resolution::Final:
        out_.final += n.w;
        add_end(out_.finals, fidx_, end_config(n), n.w);
        break;
      case Resolution::Blocked:
        out_.blocked += n.w;
        add_end(out_.blockeds, bidx_, end_config(n), n.w);
        if (lim_.explain) add_stuck(out_.stuck_ends, sidx_, shown(end_config(n)), n.w);
        break;
      case Resolution::Jump: {
        ++out_.stats.transitions;
        const size_t ei = static_cast<size_t>(n.end());
        const End& en = ends_[ei];
        auto jump_to = [&](const Num& et) {
          if (lim_.horizon && *lim_.horizon < et) {
            out_.cut += n.w;
            if (lim_.explain) out_.cut_ends.push_back(EndConfig<W>{shown(end_config(n)), n.w, true, now_});
            return;
          }
          // (the last jump's bucket again: most jumps of a time point
          // go to the same one, and nothing else touches the agenda here)
          if (!next_b || !et.identical(next_t)) {
            next_b = &agenda_.at(et);
            next_t = et;
          }
          auto [e, fresh] = next_b->emplace(wides_, en.at, et, n.w);
          if (!fresh) {
            e->second += n.w;
            ++out_.stats.merges;
          } else {
            ++live_agenda_;
            if (weigh_) extra_agenda_ += extra(wides_.prog(en.at));
          }
        };
        if (ei < first_end_) {  // the wake time as the summary's replay makes it
          const Num& tc = end_tc_[ei];
          jump_to(tc.is_zero() ? en.t : tc == Num(1) ? now_ + en.t : tc * now_ + en.t);
        } else {
          jump_to(en.t);
        }
        break;
      }
      case Resolution::Step: {
        const auto& pr = probs_[n.depth_or_p];
        for (int k = 0; k < n.n; ++k) {
          auto& cn = nodes_[static_cast<size_t>(n.child_idx[k])];
          if constexpr (std::is_same_v<W, double>) support::add_product(cn.w, n.w, pr.p[k]);
          else support::add_product(cn.w, n.w, weight_from<W>(pr.p[k]));
        }
      }
        break;
      case Resolution::Error:  // thrown when resolved
        break;
    }
  }
}

template <class W, class Wd>
size_t ExactDriver<W, Wd>::held_bytes() {
  // What the live configurations cost the driver (their states and programs
  // are interned and shared, and not counted here).
  size_t bytes = bucket_.bytes() + index_.bytes() + wides_.bytes() + nodes_.capacity() * sizeof(Node<W>) +
                 ends_.capacity() * sizeof(End) + probs_.bytes();
  agenda_.for_each([&](Bucket& b) { bytes += b.bytes() + sizeof(Num) + 4 * sizeof(void*); });
  return bytes;
}

template class ExactDriver<double, Wides>;
template class ExactDriver<double, NoWides>;
template class ExactDriver<Rational, Wides>;
template class ExactDriver<Rational, NoWides>;

}  // namespace detail

template <class W>
Outcome<W> project_exact(Stepper& st, const std::vector<Start>& starts, const Limits& lim, Collection* shared) {
  // Compact keys unless the first configurations are wide already (a
  // configuration that becomes wide later goes through the side tables).
  bool wide = lim.max_steps.has_value();
  for (auto& s : starts) wide = wide || s.c.aux || s.c.steps;
  if (wide) return detail::ExactDriver<W, detail::NoWides>(st, starts, lim, shared).run();
  return detail::ExactDriver<W, detail::Wides>(st, starts, lim, shared).run();
}

template Outcome<double> project_exact<double>(Stepper&, const std::vector<Start>&, const Limits&, Collection*);
template Outcome<support::Rational> project_exact<support::Rational>(Stepper&, const std::vector<Start>&, const Limits&,
                                                                     Collection*);

}  // namespace pg::projection
