// Exact projection (the paper's doPr): the configurations of each time
// point expanded into a graph, merged, weights propagated through it in
// topological order; docs/architecture.md, "Exact projection".
#include "projection/exact.hpp"

#include <chrono>
#include <fstream>
#include <type_traits>
#include <unordered_map>

#include "projection/agenda.hpp"
#include "projection/collection.hpp"
#include "projection/ends.hpp"
#include "projection/exact_keys.hpp"
#include "projection/summary.hpp"
#include "projection/time_point.hpp"
#include "support/flat_map.hpp"

namespace pg::projection {

using semantics::RuntimeError;
using support::Rational;
using support::weight_from;
using namespace detail;

uint64_t peak_rss_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6));
  return 0;
}

template <class W, class Wd>
Outcome<W> exact_impl(Stepper& st, const std::vector<Start>& starts, const Limits& lim, Collection* shared) {
  using Key = typename Wd::Key;
  using End = detail::End<Key>;
  auto t0 = std::chrono::steady_clock::now();
  Outcome<W> out;
  // The agenda: the configurations of each later time point, merged. Buckets
  // of finished time points are kept for reuse (no allocation per time point).
  using Bucket = CBucket<W, Wd>;
  Agenda<Bucket> agenda;
  Bucket bucket;  // the time point being expanded
  auto bucket_at = [&](const Num& t) -> Bucket& { return agenda.at(t); };
  EndIndex fidx, bidx, sidx;
  out.explained = lim.explain;
  std::unordered_map<uint32_t, size_t> nidx;
  std::vector<std::pair<int, uint32_t>> noted;  // (node, note) of the time point being expanded
  uint64_t live_agenda = 0;
  // Under --max-configs, what the live configurations count beyond one
  // each (config_weight: the processes they run), in the agenda and in the
  // time point being expanded.
  const bool weigh = lim.max_configs.has_value();
  uint64_t extra_agenda = 0, extra_nodes = 0;
  auto extra = [&](T prog) -> uint64_t { return weigh ? config_weight(prog) - 1 : 0; };
  for (auto& s : starts) {
    auto [e, fresh] = bucket_at(s.c.s->start).emplace(s.c, s.c.s->start, weight_from<W>(s.w));
    if (!fresh) e->second += weight_from<W>(s.w), ++out.stats.merges;
    else ++live_agenda, extra_agenda += extra(s.c.prog);
  }
  const bool track_steps = lim.max_steps.has_value();
  // An end configuration as the user sees it (a relative stepper's program
  // made absolute at the configuration's time).
  auto shown = [&st](Config c) {
    c.prog = st.absolute(c.prog, c.s->start);
    return c;
  };
  std::vector<Node<W>> nodes;
  std::vector<End> ends;
  // With summaries, per end: a Jump's wake time's coefficient of now
  // (Stepper::last_reuse), which a summary keeps.
  std::vector<Num> end_tc;
  // The time point's configurations, numbered as they are found (their
  // wide keys' configurations in `wides`, with those of wide ends).
  support::FlatIndex<Key, typename Wd::Hash> index;
  Wd wides;
  Probs<W> probs;
  std::vector<int> order, stack;
  Collection own(!shared && st.collectable(), lim.collect_min, st);
  Collection& gc = shared ? *shared : own;
  // Whole-time-point summaries (projection/summary.hpp): not where step
  // counts are part of the configurations (--max-steps) or the cut and
  // blocked ones are kept for --explain.
  SummaryCache<W> summaries(st.summarizable() && gc.on() && !track_steps && !lim.explain, st.summary_tally);
  std::vector<const Summary<W>*> hit;        // per root: its summary, if it holds now
  std::vector<int> lg, topo, local_of, dfs;
  std::vector<uint8_t> reached_fresh;
  std::vector<uint32_t> stamp;
  uint32_t stamp_gen = 0;
  // Appends to `dst`, in post-order (a node after everything below it), the
  // nodes reached from `root` through the children of Steps not cut by
  // --max-steps that are not stamped with stamp_gen yet (root must be:
  // it is stamped by the caller).
  // Nodes numbered below `lo` count as stamped (a root's own nodes: those
  // its expansion found, numbered from `lo` on).
  auto post_order = [&](size_t root, std::vector<int>& dst, size_t lo = 0) {
    dfs.clear();
    dfs.push_back(static_cast<int>(root) * 4);
    while (!dfs.empty()) {
      int g = dfs.back() >> 2, k = dfs.back() & 3;
      const Node<W>& nd = nodes[static_cast<size_t>(g)];
      if (nd.kind == Resolution::Step && !nd.cut && k < nd.n) {
        ++dfs.back();
        int j = nd.child_idx[k];
        if (static_cast<size_t>(j) >= lo && stamp[static_cast<size_t>(j)] != stamp_gen) {
          stamp[static_cast<size_t>(j)] = stamp_gen;
          dfs.push_back(j * 4);
        }
      } else {
        dst.push_back(g);
        dfs.pop_back();
      }
    }
  };
  std::vector<semantics::Validity> racc;  // per root: where its expansion holds
  std::vector<uint8_t> rok;
  semantics::Validity wide;  // every time a resolution can hold at (they hold within 2|now| + 2)
  wide.lo = Num(-(int64_t{1} << 62));
  wide.hi = Num(int64_t{1} << 62);
  // The last time point's graph, carried over (docs/architecture.md,
  // "Carried time-point graphs"): when a time point's roots begin with the
  // last one's, in the same order, and every one of those was replayed from
  // its summary or expanded and summarised in its own turn (and no summary
  // has been dropped since, and all of them still hold), then the time
  // point would replay those roots into the very graph the last one built:
  // the same configurations, children, probabilities, merges and
  // post-order. The graph (nodes, index, ends, probabilities, order) is then
  // kept: its weights are set to the new roots' (its ends' wake times are
  // kept relative and made absolute in the propagation), and only the roots
  // that are new are expanded or replayed. Counted
  // as the replays would count (configurations, transitions, merges, the
  // summaries' hits), and with the same order of every addition, so that
  // nothing printed changes (compact keys only: no wide configuration in it).
  struct Carry {
    bool ok = false;
    bool reorder = false;  // the replays would reach a root taken later (the post-order rebuilt from the roots)
    size_t nroots = 0;
    uint64_t configurations = 0, merges = 0, transitions = 0, epoch = 0;
    semantics::Validity acc;  // the roots' summaries' intervals, intersected
  } carry;
  size_t holes = 0;  // nodes of the carried graph taken out of it (their roots gone): colour 3
  std::vector<uint8_t> keep;
  std::vector<int> root_nodes;        // the time point's roots' nodes, in root order
  std::vector<uint32_t> seg_at, seg_lo;  // per root: where its nodes begin in `order`, and its first own node
  std::vector<uint8_t> on_own;        // per root: 1 replayed in its own turn, 2 expanded in its own turn and summarised
  std::vector<int> seg_scratch;
  // The single root's replay: what the replay below and the propagation do
  // for it (the same configurations, transitions, merges, states interned in
  // the same order, weights added in the same order).
  struct RootKey {
    uint64_t prog, s;
    uint32_t steps, idx;
  };
  std::vector<RootKey> sort_keys;
  std::vector<typename Bucket::Entry> sorted_roots;
  // What the live configurations cost the driver (their states and
  // programs are interned and shared, and not counted here).
  auto held_bytes = [&]() {
    size_t bytes = bucket.bytes() + index.bytes() + wides.bytes() + nodes.capacity() * sizeof(Node<W>) +
                   ends.capacity() * sizeof(End) + probs.bytes();
    agenda.for_each([&](Bucket& b) { bytes += b.bytes() + sizeof(Num) + 4 * sizeof(void*); });
    return bytes;
  };
  std::vector<W> fw;
  std::vector<semantics::Fluents> ff;
  auto replay_alone = [&](const Summary<W>& sm, semantics::Fluents rf, const W& rw, const Num& now) {
    const size_t nl = sm.nodes.size();
    fw.assign(nl, W{});
    ff.assign(nl, nullptr);
    ++out.stats.configurations;
    fw[0] += rw;
    ff[0] = rf;
    for (size_t li = 0; li < nl; ++li) {
      const auto& L = sm.nodes[li];
      if (L.kind == Resolution::Step) {
        for (int k = 0; k < L.n; ++k) {
          const size_t ci = static_cast<size_t>(L.child[k]);
          ++out.stats.transitions;
          if (ff[ci]) {
            ++out.stats.merges;
            continue;
          }
          ff[ci] = sm.nodes[ci].fl;
          ++out.stats.configurations;
        }
      }
    }
    ++out.stats.replayed;
    if (nl + live_agenda > out.stats.peak_configurations) {
      out.stats.peak_configurations = nl + live_agenda;
      out.stats.peak_config_bytes = held_bytes();
    }
    for (size_t li = 0; li < nl; ++li) {
      const W& nw = fw[li];
      if (support::is_zero(nw)) continue;
      const auto& L = sm.nodes[li];
      switch (static_cast<Resolution::Kind>(L.kind)) {
        case Resolution::Final:
          out.final += nw;
          add_end(out.finals, fidx, Config{L.at_prog, semantics::state_at(ff[li], now), nullptr, 0}, nw);
          break;
        case Resolution::Blocked:
          out.blocked += nw;
          add_end(out.blockeds, bidx, Config{L.at_prog, semantics::state_at(ff[li], now), nullptr, 0}, nw);
          break;
        case Resolution::Jump: {
          ++out.stats.transitions;
          const auto& J = sm.wakes[static_cast<size_t>(L.child[0])];
          Num t = J.time_c.is_zero() ? J.time_k : J.time_c == Num(1) ? now + J.time_k : J.time_c * now + J.time_k;
          if (lim.horizon && *lim.horizon < t) {
            out.cut += nw;
            break;
          }
          auto [e, fresh] = bucket_at(t).emplace(wides, Wd::make(L.at_prog, ff[li], t), t, nw);
          if (!fresh) {
            e->second += nw;
            ++out.stats.merges;
          } else {
            ++live_agenda;
          }
          break;
        }
        case Resolution::Step:
          for (int k = 0; k < L.n; ++k) {
            W& cw = fw[static_cast<size_t>(L.child[k])];
            if constexpr (std::is_same_v<W, double>) support::add_product(cw, nw, L.p[k]);
            else support::add_product(cw, nw, weight_from<W>(L.p[k]));
          }
          break;
        case Resolution::Error:
          break;
      }
    }
  };
  try {
    auto last_report = t0;
    uint64_t tick = 0;
    while (!agenda.empty()) {
      if (gc.due(live_agenda)) {
        carry.ok = false;
        nodes.clear();
        index.clear();
        wides.clear();
        agenda.for_each([&](Bucket& b) { b.mark(gc); });
        for (auto& e : out.finals) gc.mark(e.s);
        for (auto& e : out.blockeds) gc.mark(e.s);
        for (auto& e : out.stuck_ends) gc.mark(e.at);
        for (auto& e : out.cut_ends) gc.mark(e.at);
        summaries.mark();
        out.stats.collected += gc.sweep(st);
        ++out.stats.collections;
      }
      if (lim.on_progress && (++tick & 255) == 0) {
        auto now = std::chrono::steady_clock::now();
        if (now - last_report > std::chrono::seconds(2)) {
          last_report = now;
          lim.on_progress(agenda.front(), live_agenda, std::chrono::duration<double>(now - t0).count());
        }
      }
      const Num now = agenda.pop(bucket);
      live_agenda -= bucket.size();
      if (weigh)
        for (auto& [c, w] : bucket) extra_agenda -= extra(bucket.prog(c));
      extra_nodes = 0;
      if (bucket.size() == 1 && summaries.on() && !weigh && !lim.rebuild_order) {
        // One root whose summary holds now (the coin loop's every time
        // point): its replay needs no index (the summary's nodes are
        // distinct configurations, each reached first through one edge)
        // and its nodes are already in topological order.
        auto& [k, w] = bucket.entries()[0];
        const bool compact = !Wd::is_wide(k) && bucket.at_time(now);
        if (const Summary<W>* sm = compact ? summaries.find(Wd::compact_prog(k), Wd::compact_fl(k), now) : nullptr) {
          carry.ok = false;
          replay_alone(*sm, Wd::compact_fl(k), w, now);
          bucket.clear();
          continue;
        }
      }
      const bool keep_tc = summaries.on();  // (for the whole time point: a store may turn summaries off)
      noted.clear();
      // Roots, in a deterministic order (by program/state ids).
      auto& roots = bucket.entries();
      bool any_aux = false;
      for (auto& e : roots) any_aux = any_aux || (Wd::is_wide(e.first) && bucket.config(e.first).aux);
      if (roots.size() > 1 && any_aux) {
        std::sort(roots.begin(), roots.end(), [&st, &bucket](auto& ea, auto& eb) {
          const Config a = bucket.config(ea.first), b = bucket.config(eb.first);
          if (a.prog->id != b.prog->id) return a.prog->id < b.prog->id;
          const uint64_t ia = Wd::order_id(ea.first), ib = Wd::order_id(eb.first);
          if (ia != ib) return ia < ib;
          if (a.aux != b.aux) return st.aux_order(a.aux) < st.aux_order(b.aux);
          return a.steps < b.steps;
        });
      } else if (roots.size() > 1) {
        // The same order (the roots are distinct, so the keys are), sorted
        // on keys read once instead of through two pointers per comparison.
        sort_keys.clear();
        bool one_key = true;  // one program and no step counts: the ids alone order them (they differ)
        for (size_t i = 0; i < roots.size(); ++i) {
          const Key& k = roots[i].first;
          sort_keys.push_back(RootKey{bucket.prog(k)->id, Wd::order_id(k), Wd::is_wide(k) ? bucket.config(k).steps : 0,
                                      static_cast<uint32_t>(i)});
          one_key = one_key && sort_keys.back().prog == sort_keys[0].prog && sort_keys.back().steps == 0;
        }
        if (one_key)
          std::sort(sort_keys.begin(), sort_keys.end(), [](const RootKey& a, const RootKey& b) { return a.s < b.s; });
        else
          std::sort(sort_keys.begin(), sort_keys.end(), [](const RootKey& a, const RootKey& b) {
            if (a.prog != b.prog) return a.prog < b.prog;
            if (a.s != b.s) return a.s < b.s;
            return a.steps < b.steps;
          });
        sorted_roots.clear();
        for (auto& k : sort_keys) sorted_roots.push_back(std::move(roots[k.idx]));
        std::move(sorted_roots.begin(), sorted_roots.end(), roots.begin());  // (a swap would trade capacities)
      }
      // The last time point's graph carried over, or a new one.
      bool carried = false;
      size_t absent = 0;  // the carried roots that are not roots now (their weight ran out)
      if constexpr (std::is_same_v<Wd, Wides>) {
        if (carry.ok && lim.carry_graphs && summaries.on() && summaries.epoch() == carry.epoch && bucket.at_time(now) &&
            carry.acc.contains(now)) {
          // The carried roots that are roots again, in their order (the same
          // prefix, read in one pass; where one is missing, the rest through
          // the index), then the new ones, none of them in the graph.
          carried = true;
          keep.assign(carry.nroots, 0);
          size_t r = 0, j = 0;
          for (; j < roots.size() && r < carry.nroots; ++j, ++r) {
            const Key& k = roots[j].first;
            if (Wd::is_wide(k)) {
              carried = false;
              break;
            }
            if (k == index.at(static_cast<size_t>(root_nodes[r]))) {
              keep[r] = 1;
              continue;
            }
            const int g = index.find(k);
            if (g < 0) break;  // new roots from here on
            while (r < carry.nroots && root_nodes[r] != g) ++r;
            if (r == carry.nroots) {  // a configuration inside the graph (or a root out of order) is a root now
              carried = false;
              break;
            }
            keep[r] = 1;
          }
          const size_t kept = carried ? j : 0;
          for (size_t k = j; k < roots.size() && carried; ++k)
            carried = !Wd::is_wide(roots[k].first) && index.find(roots[k].first) < 0;
          if (carried) absent = carry.nroots - kept;  // (their graph is taken out below)
          if (absent * 2 > carry.nroots) carried = false, absent = 0;  // most of it gone: a new graph
          if (carried && absent) {
            // The intervals of the roots left, intersected as their replays
            // would intersect them (the new roots' expansions are valid
            // within it).
            carry.acc = wide;
            for (size_t k = 0; k < kept && carried; ++k) {
              const Summary<W>* sm = summaries.peek(Wd::compact_prog(roots[k].first), Wd::compact_fl(roots[k].first), now);
              if (sm) carry.acc.intersect(sm->valid);
              else carried = false;
            }
          }
        }
      }
      const size_t first_root = carried ? carry.nroots - absent : 0;  // the roots expanded or replayed here
      const size_t first_node = carried ? nodes.size() : 0;        // the nodes made here
      const size_t first_end = carried ? ends.size() : 0;
      if (!carried) {
        nodes.clear();
        ends.clear();
        end_tc.clear();
        index.clear();
        wides.clear();
        probs.clear();
        order.clear();
        root_nodes.clear();
        holes = 0;
      }
      bool reached_later = false;  // (absent roots: whether a root left is reached from an earlier one)
      carry.ok = false;
      const uint64_t configurations0 = out.stats.configurations, merges0 = out.stats.merges,
                     transitions0 = out.stats.transitions, epoch0 = summaries.epoch();
      // The index of configuration c, counted as found or merged; `h` its
      // hash when known (a summary's node), else ~0.
      auto get = [&](const Key& c, uint64_t h = ~uint64_t{0}) -> int {
        auto [i, fresh] = index.insert_hashed(c, h != ~uint64_t{0} ? h : index.hash_of(c));
        if (fresh) {
          nodes.push_back(Node<W>{});
          ++out.stats.configurations;
          if (weigh) extra_nodes += extra(wides.prog(c));
        } else {
          ++out.stats.merges;
        }
        return i;
      };
      size_t nroots;
      if (carried) {
        // The graph as the replays of its roots would build it now.
        // (Its ends' times are relative: see the propagation.)
        for (auto& n : nodes) n.w = W{};
        ++out.stats.carried;
        if (absent) {
          ++out.stats.carried_gone;
          // The roots that are left, and the graph reached from them (in the
          // post-order their replays would make); the rest is taken out.
          size_t k = 0;
          for (size_t r = 0; r < carry.nroots; ++r)
            if (keep[r]) root_nodes[k++] = root_nodes[r];
          root_nodes.resize(k);
          if (stamp.size() < nodes.size()) stamp.resize(nodes.size(), 0);
          ++stamp_gen;
          order.clear();
          for (size_t r = 0; r < k; ++r) {
            const size_t rn = static_cast<size_t>(root_nodes[r]);
            if (stamp[rn] == stamp_gen) {
              reached_later = true;  // (a replay would reach it before its turn)
              continue;
            }
            stamp[rn] = stamp_gen;
            post_order(rn, order);
          }
          uint64_t edges = 0;
          for (int g : order) {
            const Node<W>& n = nodes[static_cast<size_t>(g)];
            if (n.kind == Resolution::Step) edges += n.n;
          }
          for (size_t g = 0; g < nodes.size(); ++g) {
            if (stamp[g] == stamp_gen || nodes[g].colour == 3) continue;
            index.erase(g);
            nodes[g].colour = 3;
            ++holes;
          }
          // As the replays count: every configuration reached once, every
          // other arrival at one (a root included) a merge.
          out.stats.configurations += order.size();
          out.stats.transitions += edges;
          out.stats.merges += edges - (order.size() - k);

        } else {
          out.stats.configurations += carry.configurations;
          out.stats.merges += carry.merges;
          out.stats.transitions += carry.transitions;
        }
        const size_t nkept = carry.nroots - absent;
        out.stats.replayed += nkept;
        summaries.count_hits(nkept);
        for (size_t r = 0; r < nkept; ++r) nodes[static_cast<size_t>(root_nodes[r])].w += roots[r].second;
        root_nodes.resize(nkept);
        for (size_t r = nkept; r < roots.size(); ++r) {
          int i = get(roots[r].first);
          root_nodes.push_back(i);
          nodes[static_cast<size_t>(i)].w += roots[r].second;
        }
        nroots = roots.size();
      } else {
        for (auto& [c, w] : roots) {
          int i = get(Wd::is_wide(c) || !bucket.at_time(now) ? wides.key(bucket.config(c), now) : c);
          nodes[static_cast<size_t>(i)].w += w;
        }
        nroots = nodes.size();
        for (size_t r = 0; r < nroots; ++r) root_nodes.push_back(static_cast<int>(r));
      }
      // Roots whose summary holds now are replayed instead of expanded.
      hit.assign(nroots, nullptr);
      bool all_hit = summaries.on();  // then no root is expanded, and none is summarised
      if (summaries.on())
        for (size_t r = first_root; r < nroots; ++r) {
          const Key& c = index.at(static_cast<size_t>(root_nodes[r]));
          if (!Wd::is_wide(c)) hit[r] = summaries.find(Wd::compact_prog(c), Wd::compact_fl(c), now);
          all_hit = all_hit && hit[r];
        }
      seg_at.assign(nroots + 1, 0);
      seg_lo.assign(nroots, 0);
      on_own.assign(nroots, 0);
      // Depth-first expansion; a back edge is a loop that makes no progress in time.
      // With summaries: the interval over which each root's expansion is the
      // same (every resolution in it, and those of earlier roots where it
      // joins their expansion), and whether it is.
      const bool track_valid = summaries.on() && !all_hit;
      if (track_valid) {
        // (racc[r] is set when root r is expanded, and read only for an
        // expanded root: coin heads replays all but one of t + 1 roots)
        if (racc.size() < nroots) racc.resize(nroots, wide);
        rok.assign(nroots, 0);
      }
      semantics::Validity before_acc = carried ? carry.acc : wide;
      bool before_ok = true;
      // a replay reached a root taken later: the post-order is rebuilt
      bool reorder = lim.rebuild_order || (carried && (absent ? reached_later : carry.reorder));
      for (size_t r = first_root; r < nroots; ++r) {
        const size_t rn = static_cast<size_t>(root_nodes[r]);
        seg_at[r] = static_cast<uint32_t>(order.size());
        if (nodes[rn].colour) continue;
        if (hit[r]) {
          // A replay: the summarised root's sub-graph goes through the index
          // as the expansion would add it (the same configurations,
          // transitions and merges; a configuration found there already is
          // not expanded again), each node complete, so that weights
          // propagate through it as through expanded ones.
          const Summary<W>& sm = *hit[r];
          const size_t nl = sm.nodes.size();
          if (lg.size() < nl) {
            lg.resize(nl);
            reached_fresh.resize(nl);
          }
          std::fill_n(lg.begin(), nl, -1);  // (not assign: an out-of-line call per root)
          std::fill_n(reached_fresh.begin(), nl, uint8_t{0});
          lg[0] = static_cast<int>(rn);
          reached_fresh[0] = 1;
          nodes[rn].colour = 2;
          on_own[r] = 1;
          for (size_t li = 0; li < nl; ++li) {
            if (!reached_fresh[li]) continue;
            const auto& L = sm.nodes[li];
            const size_t g = static_cast<size_t>(lg[li]);
            nodes[g].kind = L.kind;
            if (L.kind == Resolution::Step) {
              nodes[g].n = L.n;
              nodes[g].depth_or_p = probs.add(L.p[0], L.p[1]);
              for (int k = 0; k < L.n; ++k) {
                const size_t c = static_cast<size_t>(L.child[k]);
                const auto& C = sm.nodes[c];
                const size_t before = nodes.size();
                int j = std::is_same_v<Wd, Wides> ? get(Wd::make(C.prog, C.fl, now), C.h) : get(Wd::make(C.prog, C.fl, now));
                ++out.stats.transitions;
                nodes[g].child_idx[k] = j;
                lg[c] = j;
                if (static_cast<size_t>(j) == before) {
                  reached_fresh[c] = 1;
                  nodes[static_cast<size_t>(j)].colour = 2;
                } else if (nodes[static_cast<size_t>(j)].colour == 0) {
                  // A root not taken yet: it is expanded or replayed in its
                  // turn, after this node is in the post-order.
                  reorder = true;
                }
              }
            } else {
              nodes[g].end() = static_cast<int>(ends.size());
              const semantics::Fluents lf = Wd::compact_fl(index.at(g));
              if (L.kind == Resolution::Jump) {
                const auto& J = sm.wakes[static_cast<size_t>(L.child[0])];
                Num t = J.time_c.is_zero() ? J.time_k : J.time_c == Num(1) ? now + J.time_k : J.time_c * now + J.time_k;
                Key at = Wd::make(L.at_prog, lf, t);
                ends.push_back(End{std::move(at), std::move(t)});
                end_tc.push_back(J.time_c);
              } else {
                ends.push_back(End{Wd::make(L.at_prog, lf, now), now});
                end_tc.emplace_back();
              }
            }
            if (lim.max_configs && nodes.size() + live_agenda + extra_nodes + extra_agenda > *lim.max_configs)
              throw RuntimeError{{}, "more than " + std::to_string(*lim.max_configs) +
                                         " configurations are live (--max-configs); projection stopped"};
          }
          // Post-order: a node after everything below it.
          for (size_t li = nl; li-- > 0;)
            if (reached_fresh[li]) order.push_back(lg[li]);
          ++out.stats.replayed;
          if (track_valid) before_acc.intersect(sm.valid);  // (rok[r] stays 0: a replayed root is not stored again)
          continue;
        }
        const size_t dfs_start = nodes.size();
        seg_lo[r] = static_cast<uint32_t>(dfs_start);
        bool joins = false, reuse_ok = summaries.on();
        if (track_valid) racc[r] = wide;
        stack.push_back(static_cast<int>(rn));
        while (!stack.empty()) {
          int i = stack.back();
          auto& n = nodes[static_cast<size_t>(i)];
          if (n.colour == 0) {
            n.colour = 1;
            // A compact configuration is resolved from its fluent part: a
            // cache's answer then makes no state (Resolution::at_fl).
            const Key ik = index.at(static_cast<size_t>(i));  // (a copy: get() below may move the index)
            const bool by_fl = std::is_same_v<Wd, Wides> && !Wd::is_wide(ik);
            const Config key = by_fl ? Config{Wd::compact_prog(ik), nullptr, nullptr, 0} : wides.config(ik, now);
            Resolution res = by_fl ? st.resolve_fl(key.prog, Wd::compact_fl(ik), now) : st.resolve(key);
            const bool lazy = res.at_fl != nullptr;
            // Where the resolution ends (final, blocked, jumped, cut), keyed
            // relative to that time.
            auto end_of = [&]() {
              if (!lazy) return End{wides.key(res.at, res.at.s->start), res.at.s->start};
              Num te = res.kind == Resolution::Jump ? res.time : now;
              Key at = Wd::make(res.at.prog, res.at_fl, te);
              return End{std::move(at), std::move(te)};
            };
            if (res.kind == Resolution::Error) throw std::move(*res.error);
            Num time_c;
            if (reuse_ok && !st.last_reuse(racc[r], time_c)) reuse_ok = false;
            for (uint32_t note : res.notes) noted.push_back({i, note});
            uint32_t steps = key.steps;
            bool cut = res.kind == Resolution::Step && track_steps && steps >= *lim.max_steps;
            nodes[static_cast<size_t>(i)].cut = cut;
            if (res.kind == Resolution::Step && !cut) {
              const uint32_t depth = nodes[static_cast<size_t>(i)].depth_or_p + 1;
              if (!track_steps && depth > semantics::kMaxInstantSteps)
                throw semantics::no_progress(st.engine(), semantics::NoProgress::TooManySteps,
                                             st.absolute(res.at.prog, now), now);
              for (int k = 0; k < res.n; ++k) {
                int j;
                if (lazy) {
                  j = get(Wd::make(res.ch[k].c.prog, res.ch_fl[k], now));  // (compact: no steps)
                } else {
                  Config c = res.ch[k].c;
                  c.steps = track_steps ? steps + 1 : 0;
                  j = get(wides.key(c, now));
                }
                nodes[static_cast<size_t>(i)].child_idx[k] = j;
                ++out.stats.transitions;
                auto& cn = nodes[static_cast<size_t>(j)];
                if (cn.colour == 1)  // on the stack: the configuration recurs at this time point
                  throw semantics::no_progress(st.engine(), semantics::NoProgress::Recurs,
                                               st.absolute(wides.prog(index.at(static_cast<size_t>(j))), now), now);
                if (cn.colour == 0) {
                  cn.depth_or_p = depth;
                  stack.push_back(j);
                } else if (static_cast<size_t>(j) < dfs_start) {
                  joins = true;  // expanded from an earlier root
                }
              }
            }
            auto& nd = nodes[static_cast<size_t>(i)];
            nd.kind = static_cast<uint8_t>(res.kind);
            if (res.kind == Resolution::Step) {
              nd.n = static_cast<uint8_t>(res.n);
              typename Probs<W>::P p[2]{};
              for (int k = 0; k < res.n; ++k) {
                if constexpr (std::is_same_v<W, double>) p[k] = weight_from<W>(res.ch[k].p);
                else p[k] = res.ch[k].p;
              }
              nd.depth_or_p = probs.add(p[0], p[1]);
            } else {
              nd.end() = static_cast<int>(ends.size());
              ends.push_back(end_of());
              if (keep_tc) end_tc.push_back(std::move(time_c));
            }
            if (cut && lim.explain) {  // where the run is when --max-steps cuts it
              nd.end() = static_cast<int>(ends.size());
              ends.push_back(end_of());
              if (keep_tc) end_tc.emplace_back();
            }
            if (lim.max_configs && nodes.size() + live_agenda + extra_nodes + extra_agenda > *lim.max_configs)
              throw RuntimeError{{}, "more than " + std::to_string(*lim.max_configs) +
                                         " configurations are live (--max-configs); projection stopped"};
          } else {
            if (n.colour == 1) {
              n.colour = 2;
              order.push_back(i);
            }
            stack.pop_back();
          }
        }
        if (summaries.on()) {
          if (joins) {
            racc[r].intersect(before_acc);
            reuse_ok = reuse_ok && before_ok;
          }
          rok[r] = reuse_ok;
          before_acc.intersect(racc[r]);
          before_ok = before_ok && reuse_ok;
        }
      }
      if (reorder) {
        // The post-order again, from the roots in their order, over every
        // node's children (every node is below a root).
        if (stamp.size() < nodes.size()) stamp.resize(nodes.size(), 0);
        ++stamp_gen;
        order.clear();
        for (size_t r = 0; r < nroots; ++r) {
          const size_t rn = static_cast<size_t>(root_nodes[r]);
          if (stamp[rn] == stamp_gen) continue;
          stamp[rn] = stamp_gen;
          post_order(rn, order);
        }
      }
      if (keep_tc && track_valid && summaries.on()) {
        // Summaries of the roots just expanded (last: a store may empty the
        // cache that `hit` points into).
        for (size_t r = 0; r < nroots; ++r) {
          if (hit[r] || !rok[r] || !summaries.on()) continue;  // (a replayed root keeps its summary)
          const size_t rn = static_cast<size_t>(root_nodes[r]);
          const Key& rk = index.at(rn);
          if (Wd::is_wide(rk)) continue;
          // The sub-graph in topological order (reverse post-order).
          if (stamp.size() < nodes.size()) stamp.resize(nodes.size(), 0);
          if (local_of.size() < nodes.size()) local_of.resize(nodes.size(), -1);
          ++stamp_gen;
          topo.clear();
          stamp[rn] = stamp_gen;
          post_order(rn, topo);  // (no node is cut: summaries are off under --max-steps)
          std::reverse(topo.begin(), topo.end());
          Summary<W> sm;
          sm.valid = racc[r];
          sm.nodes.resize(topo.size());
          for (size_t li = 0; li < topo.size(); ++li) local_of[static_cast<size_t>(topo[li])] = static_cast<int>(li);
          bool ok = true;
          for (size_t li = 0; li < topo.size() && ok; ++li) {
            const size_t g = static_cast<size_t>(topo[li]);
            const Key& ck = index.at(g);
            const Node<W>& nd = nodes[g];
            if (Wd::is_wide(ck)) {  // (a compact key of the index is at now)
              ok = false;
              break;
            }
            auto& L = sm.nodes[li];
            L.prog = Wd::compact_prog(ck);
            L.fl = Wd::compact_fl(ck);
            if constexpr (std::is_same_v<Wd, Wides>) L.h = index.hash_of(ck);
            L.kind = nd.kind;
            L.n = nd.n;
            if (nd.kind == Resolution::Step) {
              for (int k = 0; k < nd.n; ++k) {
                L.child[k] = local_of[static_cast<size_t>(nd.child_idx[k])];
                L.p[k] = probs[nd.depth_or_p].p[k];
              }
            } else {
              const End& en = ends[static_cast<size_t>(nd.end())];
              L.at_prog = wides.prog(en.at);
              if (nd.kind == Resolution::Jump) {
                L.child[0] = static_cast<int>(sm.wakes.size());
                const Num& tc = end_tc[static_cast<size_t>(nd.end())];
                // (a carried end, joined from a new root, is relative already)
                if (static_cast<size_t>(nd.end()) < first_end) sm.wakes.push_back({tc, en.t});
                else sm.wakes.push_back({tc, en.t - tc * now});
              }
            }
          }
          if (!ok || sm.valid.point || !sm.valid.contains(now)) continue;
          summaries.store(Wd::compact_prog(rk), Wd::compact_fl(rk), std::move(sm));
          if (nodes[rn].colour == 2 && seg_lo[r]) on_own[r] = 2;
        }
      }
      // Whether the next time point can carry this graph over: every root
      // replayed or expanded and summarised in its own turn, no summary
      // dropped, no wide configuration, nothing noted.
      if constexpr (std::is_same_v<Wd, Wides>) {
        bool can = lim.carry_graphs && summaries.on() && keep_tc && summaries.epoch() == epoch0 && !weigh && !lim.rebuild_order &&
                   noted.empty() && wides.empty() && holes * 8 <= nodes.size();
        // With nodes taken out, a new graph instead of one that outgrows the
        // memory a new one would fit in (the nodes and the index's keys).
        if (holes && nodes.size() + (nodes.size() - first_node) + 16 > nodes.capacity()) can = false;
        for (size_t r = first_root; r < nroots && can; ++r) can = on_own[r] == 1 || (on_own[r] == 2 && !hit[r]);
        // The next time point computes the wake times as a replay does
        // (exact times only: below, each end's time is made relative).
        for (size_t i = first_node; i < nodes.size() && can; ++i) {
          const Node<W>& n = nodes[i];
          if (n.kind == Resolution::Jump) {
            const size_t e = static_cast<size_t>(n.end());
            can = ends[e].t.exact() && end_tc[e].exact();
          }
        }
        if (can) {
          carry.ok = true;
          carry.reorder = reorder;
          carry.nroots = nroots;
          carry.configurations = out.stats.configurations - configurations0;
          carry.merges = out.stats.merges - merges0;
          carry.transitions = out.stats.transitions - transitions0;
          carry.epoch = summaries.epoch();
          carry.acc = before_acc;
        }
      }
      if (nodes.size() - holes + live_agenda > out.stats.peak_configurations) {
        out.stats.peak_configurations = nodes.size() - holes + live_agenda;
        out.stats.peak_config_bytes = held_bytes();
      }
      // The configuration a final, blocked, jumping or cut node ends in.
      // (A carried end, numbered below first_end: its time is relative, a
      // final or blocked one's now.)
      auto end_config = [&](const Node<W>& n) {
        const End& en = ends[static_cast<size_t>(n.end())];
        return wides.config(en.at, static_cast<size_t>(n.end()) < first_end ? now : en.t);
      };
      // Propagate weights in topological order (reverse post-order).
      Bucket* next_b = nullptr;  // the bucket of time next_t
      Num next_t;
      for (size_t oi = order.size(); oi-- > 0;) {
        auto& n = nodes[static_cast<size_t>(order[oi])];
        if (support::is_zero(n.w)) continue;
        if (n.cut) {
          out.cut += n.w;
          if (lim.explain) out.cut_ends.push_back(EndConfig<W>{shown(end_config(n)), n.w, false, now});
          continue;
        }
        switch (static_cast<Resolution::Kind>(n.kind)) {
          case Resolution::Final:
            out.final += n.w;
            add_end(out.finals, fidx, end_config(n), n.w);
            break;
          case Resolution::Blocked:
            out.blocked += n.w;
            add_end(out.blockeds, bidx, end_config(n), n.w);
            if (lim.explain) add_stuck(out.stuck_ends, sidx, shown(end_config(n)), n.w);
            break;
          case Resolution::Jump: {
            ++out.stats.transitions;
            const size_t ei = static_cast<size_t>(n.end());
            const End& en = ends[ei];
            auto jump_to = [&](const Num& et) {
              if (lim.horizon && *lim.horizon < et) {
                out.cut += n.w;
                if (lim.explain) out.cut_ends.push_back(EndConfig<W>{shown(end_config(n)), n.w, true, now});
                return;
              }
              // (the last jump's bucket again: most jumps of a time point
              // go to the same one, and nothing else touches the agenda here)
              if (!next_b || !et.identical(next_t)) {
                next_b = &bucket_at(et);
                next_t = et;
              }
              auto [e, fresh] = next_b->emplace(wides, en.at, et, n.w);
              if (!fresh) {
                e->second += n.w;
                ++out.stats.merges;
              } else {
                ++live_agenda;
                if (weigh) extra_agenda += extra(wides.prog(en.at));
              }
            };
            if (ei < first_end) {  // the wake time as the summary's replay makes it
              const Num& tc = end_tc[ei];
              jump_to(tc.is_zero() ? en.t : tc == Num(1) ? now + en.t : tc * now + en.t);
            } else {
              jump_to(en.t);
            }
            break;
          }
          case Resolution::Step: {
            const auto& pr = probs[n.depth_or_p];
            for (int k = 0; k < n.n; ++k) {
              auto& cn = nodes[static_cast<size_t>(n.child_idx[k])];
              if constexpr (std::is_same_v<W, double>) support::add_product(cn.w, n.w, pr.p[k]);
              else support::add_product(cn.w, n.w, weight_from<W>(pr.p[k]));
            }
          }
            break;
          case Resolution::Error:  // thrown when resolved
            break;
        }
      }
      for (auto& [i, note] : noted)
        if (!support::is_zero(nodes[static_cast<size_t>(i)].w)) add_note(out.notes, nidx, note, nodes[static_cast<size_t>(i)].w);
      if (carry.ok) {
        // After the propagation (which follows this time point's own
        // order): the new ends' wake times relative, as the carried ones
        // are, and the post-order as the next time point's replays would
        // make it: an expanded root's own nodes in the order of its summary
        // (children in order) instead of the expansion's (children last
        // first).
        for (size_t i = first_node; i < nodes.size(); ++i)
          if (nodes[i].kind == Resolution::Jump) {
            End& en = ends[static_cast<size_t>(nodes[i].end())];
            en.t = en.t - end_tc[static_cast<size_t>(nodes[i].end())] * now;
          }
        if (!carry.reorder) {
          if (stamp.size() < nodes.size()) stamp.resize(nodes.size(), 0);
          seg_at[nroots] = static_cast<uint32_t>(order.size());
          for (size_t r = first_root; r < nroots && carry.ok; ++r) {
            if (on_own[r] != 2) continue;
            const size_t rn = static_cast<size_t>(root_nodes[r]);
            ++stamp_gen;
            stamp[rn] = stamp_gen;
            seg_scratch.clear();
            post_order(rn, seg_scratch, seg_lo[r]);
            const size_t at = seg_at[r], len = (r + 1 < nroots ? seg_at[r + 1] : seg_at[nroots]) - at;
            if (seg_scratch.size() != len) {
              carry.ok = false;  // (not expected: the same nodes)
              break;
            }
            std::copy(seg_scratch.begin(), seg_scratch.end(), order.begin() + static_cast<std::ptrdiff_t>(at));
          }
        }
      }
      bucket.clear();
    }
    // A last collection, so that what the projection left behind does not
    // become permanent when the scope closes: only the end states survive.
    // (A shared scope stays open: its owner collects.)
    if (gc.on() && !shared) {
      nodes.clear();
      index.clear();
      wides.clear();
      for (auto& e : out.finals) gc.mark(e.s);
      for (auto& e : out.blockeds) gc.mark(e.s);
      for (auto& e : out.stuck_ends) gc.mark(e.at);
      for (auto& e : out.cut_ends) gc.mark(e.at);
      out.stats.collected += gc.sweep(st);
      ++out.stats.collections;
    }
  } catch (const RuntimeError& e) {
    out.error = true;
    out.error_loc = e.loc;
    out.error_message = e.message;
  }
  finish_stats(out.stats, t0, !shared);
  return out;
}

template <class W>
Outcome<W> project_exact(Stepper& st, const std::vector<Start>& starts, const Limits& lim, Collection* shared) {
  // Compact keys unless the first configurations are wide already (a
  // configuration that becomes wide later goes through the side tables).
  bool wide = lim.max_steps.has_value();
  for (auto& s : starts) wide = wide || s.c.aux || s.c.steps;
  return wide ? exact_impl<W, NoWides>(st, starts, lim, shared) : exact_impl<W, Wides>(st, starts, lim, shared);
}

template Outcome<double> project_exact<double>(Stepper&, const std::vector<Start>&, const Limits&, Collection*);
template Outcome<Rational> project_exact<Rational>(Stepper&, const std::vector<Start>&, const Limits&, Collection*);

}  // namespace pg::projection
