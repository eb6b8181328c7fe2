// What the exact driver (exact_driver.hpp) keeps from a time point for later
// ones: the summaries of the roots it expanded (projection/summary.hpp), and
// the whole graph, carried over to the next time point when its roots begin
// with this one's (docs/architecture.md, "Carried time-point graphs").
#include <algorithm>
#include <type_traits>

#include "projection/exact_driver.hpp"

namespace pg::projection::detail {

using support::Rational;

template <class W, class Wd>
void ExactDriver<W, Wd>::may_carry() {
  auto& roots = bucket_.entries();
  if (carry_.ok && lim_.carry_graphs && summaries_.on() && summaries_.epoch() == carry_.epoch && bucket_.at_time(now_) &&
      carry_.acc.contains(now_)) {
    // The carried roots that are roots again, in their order (the same
    // prefix, read in one pass; where one is missing, the rest through
    // the index), then the new ones, none of them in the graph.
    carried_ = true;
    keep_.assign(carry_.nroots, 0);
    size_t r = 0, j = 0;
    for (; j < roots.size() && r < carry_.nroots; ++j, ++r) {
      const Key& k = roots[j].first;
      if (Wd::is_wide(k)) {
        carried_ = false;
        break;
      }
      if (k == index_.at(static_cast<size_t>(root_nodes_[r]))) {
        keep_[r] = 1;
        continue;
      }
      const int g = index_.find(k);
      if (g < 0) break;  // new roots from here on
      while (r < carry_.nroots && root_nodes_[r] != g) ++r;
      if (r == carry_.nroots) {  // a configuration inside the graph (or a root out of order) is a root now
        carried_ = false;
        break;
      }
      keep_[r] = 1;
    }
    const size_t kept = carried_ ? j : 0;
    for (size_t k = j; k < roots.size() && carried_; ++k)
      carried_ = !Wd::is_wide(roots[k].first) && index_.find(roots[k].first) < 0;
    if (carried_) absent_ = carry_.nroots - kept;  // (their graph is taken out below)
    if (absent_ * 2 > carry_.nroots) carried_ = false, absent_ = 0;  // most of it gone: a new graph
    if (carried_ && absent_) {
      // The intervals of the roots left, intersected as their replays
      // would intersect them (the new roots' expansions are valid
      // within it).
      carry_.acc = wide_;
      for (size_t k = 0; k < kept && carried_; ++k) {
        const Summary<W>* sm = summaries_.peek(Wd::compact_prog(roots[k].first), Wd::compact_fl(roots[k].first), now_);
        if (sm) carry_.acc.intersect(sm->valid);
        else carried_ = false;
      }
    }
  }
}

template <class W, class Wd>
void ExactDriver<W, Wd>::take_carried() {
  auto& roots = bucket_.entries();
  // The graph as the replays of its roots would build it now.
  // (Its ends' times are relative: see the propagation.)
  for (auto& n : nodes_) n.w = W{};
  ++out_.stats.carried;
  if (absent_) {
    ++out_.stats.carried_gone;
    // The roots that are left, and the graph reached from them (in the
    // post-order their replays would make); the rest is taken out.
    size_t k = 0;
    for (size_t r = 0; r < carry_.nroots; ++r)
      if (keep_[r]) root_nodes_[k++] = root_nodes_[r];
    root_nodes_.resize(k);
    if (stamp_.size() < nodes_.size()) stamp_.resize(nodes_.size(), 0);
    ++stamp_gen_;
    order_.clear();
    for (size_t r = 0; r < k; ++r) {
      const size_t rn = static_cast<size_t>(root_nodes_[r]);
      if (stamp_[rn] == stamp_gen_) {
        reached_later_ = true;  // (a replay would reach it before its turn)
        continue;
      }
      stamp_[rn] = stamp_gen_;
      post_order(rn, order_);
    }
    uint64_t edges = 0;
    for (int g : order_) {
      const Node<W>& n = nodes_[static_cast<size_t>(g)];
      if (n.kind == Resolution::Step) edges += n.n;
    }
    for (size_t g = 0; g < nodes_.size(); ++g) {
      if (stamp_[g] == stamp_gen_ || nodes_[g].colour == 3) continue;
      index_.erase(g);
      nodes_[g].colour = 3;
      ++holes_;
    }
    // As the replays count: every configuration reached once, every
    // other arrival at one (a root included) a merge.
    out_.stats.configurations += order_.size();
    out_.stats.transitions += edges;
    out_.stats.merges += edges - (order_.size() - k);

  } else {
    out_.stats.configurations += carry_.configurations;
    out_.stats.merges += carry_.merges;
    out_.stats.transitions += carry_.transitions;
  }
  const size_t nkept = carry_.nroots - absent_;
  out_.stats.replayed += nkept;
  summaries_.count_hits(nkept);
  for (size_t r = 0; r < nkept; ++r) nodes_[static_cast<size_t>(root_nodes_[r])].w += roots[r].second;
  root_nodes_.resize(nkept);
  for (size_t r = nkept; r < roots.size(); ++r) {
    int i = get(roots[r].first);
    root_nodes_.push_back(i);
    nodes_[static_cast<size_t>(i)].w += roots[r].second;
  }
  nroots_ = roots.size();
}

template <class W, class Wd>
void ExactDriver<W, Wd>::store_summaries() {
  // Summaries of the roots just expanded (last: a store may empty the
  // cache that `hit` points into).
  for (size_t r = 0; r < nroots_; ++r) {
    if (hit_[r] || !rok_[r] || !summaries_.on()) continue;  // (a replayed root keeps its summary)
    const size_t rn = static_cast<size_t>(root_nodes_[r]);
    const Key& rk = index_.at(rn);
    if (Wd::is_wide(rk)) continue;
    // The sub-graph in topological order (reverse post-order).
    if (stamp_.size() < nodes_.size()) stamp_.resize(nodes_.size(), 0);
    if (local_of_.size() < nodes_.size()) local_of_.resize(nodes_.size(), -1);
    ++stamp_gen_;
    topo_.clear();
    stamp_[rn] = stamp_gen_;
    post_order(rn, topo_);  // (no node is cut: summaries are off under --max-steps)
    std::reverse(topo_.begin(), topo_.end());
    Summary<W> sm;
    sm.valid = racc_[r];
    sm.nodes.resize(topo_.size());
    for (size_t li = 0; li < topo_.size(); ++li) local_of_[static_cast<size_t>(topo_[li])] = static_cast<int>(li);
    bool ok = true;
    for (size_t li = 0; li < topo_.size() && ok; ++li) {
      const size_t g = static_cast<size_t>(topo_[li]);
      const Key& ck = index_.at(g);
      const Node<W>& nd = nodes_[g];
      if (Wd::is_wide(ck)) {  // (a compact key of the index is at now)
        ok = false;
        break;
      }
      auto& L = sm.nodes[li];
      L.prog = Wd::compact_prog(ck);
      L.fl = Wd::compact_fl(ck);
      if constexpr (std::is_same_v<Wd, Wides>) L.h = index_.hash_of(ck);
      L.kind = nd.kind;
      L.n = nd.n;
      if (nd.kind == Resolution::Step) {
        for (int k = 0; k < nd.n; ++k) {
          L.child[k] = local_of_[static_cast<size_t>(nd.child_idx[k])];
          L.p[k] = probs_[nd.depth_or_p].p[k];
        }
      } else {
        const End& en = ends_[static_cast<size_t>(nd.end())];
        L.at_prog = wides_.prog(en.at);
        if (nd.kind == Resolution::Jump) {
          L.child[0] = static_cast<int>(sm.wakes.size());
          const Num& tc = end_tc_[static_cast<size_t>(nd.end())];
          // (a carried end, joined from a new root, is relative already)
          if (static_cast<size_t>(nd.end()) < first_end_) sm.wakes.push_back({tc, en.t});
          else sm.wakes.push_back({tc, en.t - tc * now_});
        }
      }
    }
    if (!ok || sm.valid.point || !sm.valid.contains(now_)) continue;
    summaries_.store(Wd::compact_prog(rk), Wd::compact_fl(rk), std::move(sm));
    if (nodes_[rn].colour == 2 && seg_lo_[r]) on_own_[r] = 2;
  }
}

template <class W, class Wd>
void ExactDriver<W, Wd>::decide_carry() {
  // Whether the next time point can carry this graph over: every root
  // replayed or expanded and summarised in its own turn, no summary
  // dropped, no wide configuration, nothing noted.
  if constexpr (std::is_same_v<Wd, Wides>) {
    bool can = lim_.carry_graphs && summaries_.on() && keep_tc_ && summaries_.epoch() == epoch0_ && !weigh_ && !lim_.rebuild_order &&
               noted_.empty() && wides_.empty() && holes_ * 8 <= nodes_.size();
    // With nodes taken out, a new graph instead of one that outgrows the
    // memory a new one would fit in (the nodes and the index's keys).
    if (holes_ && nodes_.size() + (nodes_.size() - first_node_) + 16 > nodes_.capacity()) can = false;
    for (size_t r = first_root_; r < nroots_ && can; ++r) can = on_own_[r] == 1 || (on_own_[r] == 2 && !hit_[r]);
    // The next time point computes the wake times as a replay does
    // (exact times only: below, each end's time is made relative).
    for (size_t i = first_node_; i < nodes_.size() && can; ++i) {
      const Node<W>& n = nodes_[i];
      if (n.kind == Resolution::Jump) {
        const size_t e = static_cast<size_t>(n.end());
        can = ends_[e].t.exact() && end_tc_[e].exact();
      }
    }
    if (can) {
      carry_.ok = true;
      carry_.reorder = reorder_;
      carry_.nroots = nroots_;
      carry_.configurations = out_.stats.configurations - configurations0_;
      carry_.merges = out_.stats.merges - merges0_;
      carry_.transitions = out_.stats.transitions - transitions0_;
      carry_.epoch = summaries_.epoch();
      carry_.acc = before_acc_;
    }
  }
}

template <class W, class Wd>
void ExactDriver<W, Wd>::prepare_carry() {
  // After the propagation (which follows this time point's own
  // order): the new ends' wake times relative, as the carried ones
  // are, and the post-order as the next time point's replays would
  // make it: an expanded root's own nodes in the order of its summary
  // (children in order) instead of the expansion's (children last
  // first).
  for (size_t i = first_node_; i < nodes_.size(); ++i)
    if (nodes_[i].kind == Resolution::Jump) {
      End& en = ends_[static_cast<size_t>(nodes_[i].end())];
      en.t = en.t - end_tc_[static_cast<size_t>(nodes_[i].end())] * now_;
    }
  if (!carry_.reorder) {
    if (stamp_.size() < nodes_.size()) stamp_.resize(nodes_.size(), 0);
    seg_at_[nroots_] = static_cast<uint32_t>(order_.size());
    for (size_t r = first_root_; r < nroots_ && carry_.ok; ++r) {
      if (on_own_[r] != 2) continue;
      const size_t rn = static_cast<size_t>(root_nodes_[r]);
      ++stamp_gen_;
      stamp_[rn] = stamp_gen_;
      seg_scratch_.clear();
      post_order(rn, seg_scratch_, seg_lo_[r]);
      const size_t at = seg_at_[r], len = (r + 1 < nroots_ ? seg_at_[r + 1] : seg_at_[nroots_]) - at;
      if (seg_scratch_.size() != len) {
        carry_.ok = false;  // (not expected: the same nodes)
        break;
      }
      std::copy(seg_scratch_.begin(), seg_scratch_.end(), order_.begin() + static_cast<std::ptrdiff_t>(at));
    }
  }
}

#define PG_EXACT_CARRY(W, Wd)                      \
  template void ExactDriver<W, Wd>::may_carry();       \
  template void ExactDriver<W, Wd>::take_carried();    \
  template void ExactDriver<W, Wd>::store_summaries(); \
  template void ExactDriver<W, Wd>::decide_carry();    \
  template void ExactDriver<W, Wd>::prepare_carry();
PG_EXACT_CARRY(double, Wides)
PG_EXACT_CARRY(double, NoWides)
PG_EXACT_CARRY(Rational, Wides)
PG_EXACT_CARRY(Rational, NoWides)
#undef PG_EXACT_CARRY

}  // namespace pg::projection::detail
