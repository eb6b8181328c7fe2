// The exact driver (docs/architecture.md, "Exact projection"): the agenda of
// time points, each expanded into a graph of merged configurations whose
// weights are then propagated in topological order. exact.cpp holds the time
// point (roots, expansion, replays, propagation); exact_carry.cpp what is
// kept from one time point for later ones (summaries stored, the graph
// carried over).
#pragma once
#include <chrono>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "projection/agenda.hpp"
#include "projection/collection.hpp"
#include "projection/ends.hpp"
#include "projection/exact.hpp"
#include "projection/exact_keys.hpp"
#include "projection/summary.hpp"
#include "projection/time_point.hpp"
#include "support/flat_map.hpp"

namespace pg::projection::detail {

// One exact projection: made, run once. W is the weight (double or
// Rational), Wd how configurations are keyed (Wides: compact keys; NoWides:
// whole configurations, where the first ones are wide already).
template <class W, class Wd>
class ExactDriver {
 public:
  ExactDriver(Stepper& st, const std::vector<Start>& starts, const Limits& lim, Collection* shared);
  ExactDriver(const ExactDriver&) = delete;
  ExactDriver& operator=(const ExactDriver&) = delete;
  // Projects until the agenda is empty (or a runtime error, which the
  // outcome then carries).
  Outcome<W> run();

 private:
  using Key = typename Wd::Key;
  using End = detail::End<Key>;
  using Bucket = CBucket<W, Wd>;
  using Entry = typename Bucket::Entry;

  // ---- exact.cpp: the time point
  void collect();           // a collection between time points
  void final_collection();  // the last: only the end states survive
  // The one-root time point whose summary holds now, replayed without an
  // index (the coin loop's every time point); false when it is not one.
  bool replay_single();
  void replay_alone(const Summary<W>& sm, semantics::Fluents rf, const W& rw);
  void time_point();  // any other time point
  void sort_roots();  // in a deterministic order (by program/state ids)
  void new_graph();   // an empty graph for the time point
  void add_roots();   // the bucket's roots as the graph's first nodes
  void replay_root(size_t r, const Summary<W>& sm);
  void expand_root(size_t r);
  void rebuild_order();  // the post-order again, from the roots in their order
  void propagate();
  size_t held_bytes();

  // ---- exact_carry.cpp: what later time points reuse
  // Whether the last time point's graph can be carried over: sets carried_,
  // and absent_ (the carried roots that are not roots now).
  void may_carry();
  // The carried graph as the replays of its roots would build it now, and
  // the new roots added to it.
  void take_carried();
  void store_summaries();  // of the roots just expanded
  // Whether the next time point can carry this graph over (sets carry_).
  void decide_carry();
  // After the propagation, the graph as the next time point would replay it.
  void prepare_carry();

  // The index of configuration c, counted as found or merged; `h` its hash
  // when known (a summary's node), else ~0.
  [[gnu::always_inline]] int get(const Key& c, uint64_t h = ~uint64_t{0}) {
    auto [i, fresh] = index_.insert_hashed(c, h != ~uint64_t{0} ? h : index_.hash_of(c));
    if (fresh) {
      nodes_.push_back(Node<W>{});
      ++out_.stats.configurations;
      if (weigh_) extra_nodes_ += extra(wides_.prog(c));
    } else {
      ++out_.stats.merges;
    }
    return i;
  }
  // Appends to `dst`, in post-order (a node after everything below it), the
  // nodes reached from `root` through the children of Steps not cut by
  // --max-steps that are not stamped with stamp_gen_ yet (root must be: it
  // is stamped by the caller). Nodes numbered below `lo` count as stamped
  // (a root's own nodes: those its expansion found, numbered from `lo` on).
  void post_order(size_t root, std::vector<int>& dst, size_t lo = 0) {
    dfs_.clear();
    dfs_.push_back(static_cast<int>(root) * 4);
    while (!dfs_.empty()) {
      int g = dfs_.back() >> 2, k = dfs_.back() & 3;
      const Node<W>& nd = nodes_[static_cast<size_t>(g)];
      if (nd.kind == Resolution::Step && !nd.cut && k < nd.n) {
        ++dfs_.back();
        int j = nd.child_idx[k];
        if (static_cast<size_t>(j) >= lo && stamp_[static_cast<size_t>(j)] != stamp_gen_) {
          stamp_[static_cast<size_t>(j)] = stamp_gen_;
          dfs_.push_back(j * 4);
        }
      } else {
        dst.push_back(g);
        dfs_.pop_back();
      }
    }
  }
  // What a configuration counts under --max-configs beyond one (the
  // processes it runs).
  uint64_t extra(T prog) const { return weigh_ ? config_weight(prog) - 1 : 0; }
  // An end configuration as the user sees it (a relative stepper's program
  // made absolute at the configuration's time).
  Config shown(Config c) const {
    c.prog = st_.absolute(c.prog, c.s->start);
    return c;
  }
  // The configuration a final, blocked, jumping or cut node ends in. (A
  // carried end, numbered below first_end_: its time is relative, a final
  // or blocked one's now.)
  Config end_config(const Node<W>& n) const {
    const End& en = ends_[static_cast<size_t>(n.end())];
    return wides_.config(en.at, static_cast<size_t>(n.end()) < first_end_ ? now_ : en.t);
  }

  Stepper& st_;
  const Limits& lim_;
  Collection* shared_;
  std::chrono::steady_clock::time_point t0_;
  Outcome<W> out_;
  const bool weigh_;        // --max-configs: live configurations weighed by their processes
  const bool track_steps_;  // --max-steps: step counts are part of the configurations

  // The agenda: the configurations of each later time point, merged.
  // Buckets of finished time points are kept for reuse (no allocation per
  // time point).
  Agenda<Bucket> agenda_;
  Bucket bucket_;  // the time point being expanded
  uint64_t live_agenda_ = 0;
  // Under --max-configs, what the live configurations count beyond one each
  // (extra()), in the agenda and in the time point being expanded.
  uint64_t extra_agenda_ = 0, extra_nodes_ = 0;
  EndIndex fidx_, bidx_, sidx_;
  std::unordered_map<uint32_t, size_t> nidx_;
  std::vector<std::pair<int, uint32_t>> noted_;  // (node, note) of the time point being expanded

  // The time point's graph. Node i's configuration is entry i of the index
  // (its wide keys' configurations in wides_, with those of wide ends).
  std::vector<Node<W>> nodes_;
  std::vector<End> ends_;
  // With summaries, per end: a Jump's wake time's coefficient of now
  // (Stepper::last_reuse), which a summary keeps.
  std::vector<Num> end_tc_;
  support::FlatIndex<Key, typename Wd::Hash> index_;
  Wd wides_;
  Probs<W> probs_;
  std::vector<int> order_, stack_;
  std::vector<int> root_nodes_;  // the time point's roots' nodes, in root order
  size_t holes_ = 0;             // nodes of a carried graph taken out of it (their roots gone): colour 3

  Collection own_;
  Collection& gc_;
  // Whole-time-point summaries (projection/summary.hpp): not where step
  // counts are part of the configurations (--max-steps) or the cut and
  // blocked ones are kept for --explain.
  SummaryCache<W> summaries_;
  std::vector<const Summary<W>*> hit_;  // per root: its summary, if it holds now
  std::vector<int> lg_, topo_, local_of_, dfs_;
  std::vector<uint8_t> reached_fresh_;
  std::vector<uint32_t> stamp_;
  uint32_t stamp_gen_ = 0;
  std::vector<semantics::Validity> racc_;  // per root: where its expansion holds
  std::vector<uint8_t> rok_;
  semantics::Validity wide_;  // every time a resolution can hold at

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
  // that are new are expanded or replayed. Counted as the replays would
  // count (configurations, transitions, merges, the summaries' hits), and
  // with the same order of every addition, so that nothing printed changes
  // (compact keys only: no wide configuration in it).
  struct Carry {
    bool ok = false;
    bool reorder = false;  // the replays would reach a root taken later (the post-order rebuilt from the roots)
    size_t nroots = 0;
    uint64_t configurations = 0, merges = 0, transitions = 0, epoch = 0;
    semantics::Validity acc;  // the roots' summaries' intervals, intersected
  } carry_;
  std::vector<uint8_t> keep_;                // per carried root: whether it is a root again
  std::vector<uint32_t> seg_at_, seg_lo_;   // per root: where its nodes begin in order_, and its first own node
  std::vector<uint8_t> on_own_;              // per root: 1 replayed in its own turn, 2 expanded in its own turn and summarised
  std::vector<int> seg_scratch_;

  // Sorting the roots on keys read once.
  struct RootKey {
    uint64_t prog, s;
    uint32_t steps, idx;
  };
  std::vector<RootKey> sort_keys_;
  std::vector<Entry> sorted_roots_;
  // replay_alone's weights and fluent parts per summary node.
  std::vector<W> fw_;
  std::vector<semantics::Fluents> ff_;

  // The time point being expanded.
  Num now_;
  bool keep_tc_ = false;  // summaries on at its start (a store may turn them off)
  bool carried_ = false;  // the last graph carried over
  size_t absent_ = 0;     // carried roots that are not roots now (their weight ran out)
  size_t first_root_ = 0, first_node_ = 0, first_end_ = 0;  // the roots, nodes and ends made here
  size_t nroots_ = 0;
  bool reached_later_ = false;  // (absent roots: whether a root left is reached from an earlier one)
  bool track_valid_ = false;    // the interval over which each root's expansion holds is tracked
  semantics::Validity before_acc_;  // the intervals of the roots so far, intersected
  bool before_ok_ = true;
  bool reorder_ = false;  // a replay reached a root taken later: the post-order is rebuilt
  uint64_t configurations0_ = 0, merges0_ = 0, transitions0_ = 0, epoch0_ = 0;  // the counts at its start
};

}  // namespace pg::projection::detail
