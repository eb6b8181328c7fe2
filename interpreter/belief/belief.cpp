#include "belief/belief.hpp"

#include <algorithm>
#include <cmath>

#include "ast/printer.hpp"
#include "semantics/walk.hpp"

namespace pg::belief {

using semantics::RuntimeError;
using semantics::TurnKind;
using support::Rational;

template <class W>
bool Updater<W>::Eq::operator()(const BeliefNode<W>* a, const BeliefNode<W>* b) const {
  if (a->hash != b->hash || a->entries.size() != b->entries.size()) return false;
  for (size_t i = 0; i < a->entries.size(); ++i) {
    auto& x = a->entries[i];
    auto& y = b->entries[i];
    if (x.s != y.s || x.ll != y.ll || !(x.w == y.w)) return false;
  }
  return true;
}

template <class W>
double Updater<W>::next_uniform() {
  uint64_t z = (rng_state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

template <class W>
std::vector<Entry<W>> Updater<W>::resample(std::vector<Entry<W>> es) {
  // Stratified resampling of particles_ particles from the merged entries:
  // particle i is drawn at (i + U_i) * step with its own uniform U_i. (One
  // shared offset, systematic resampling, would be wrong here: after a
  // resampling every entry weighs whole steps, the branches of a prob split
  // those steps identically, and one offset then picks the same branch in all
  // of them.)
  double total = 0;
  for (auto& e : es) total += support::to_double(e.w);
  double step = total / static_cast<double>(particles_);
  std::vector<Entry<W>> out;
  size_t i = 0;
  double acc = 0;
  double u = next_uniform() * step;
  for (auto& e : es) {
    acc += support::to_double(e.w);
    size_t k = 0;
    while (i < particles_ && u < acc) {
      ++k;
      ++i;
      u = (static_cast<double>(i) + next_uniform()) * step;
    }
    if (k) out.push_back(Entry<W>{e.s, e.ll, support::weight_from<W>(Num(static_cast<int64_t>(k)))});
  }
  if (i < particles_ && !out.empty()) {  // rounding at the very end: give the rest to the last entry
    out.back().w += support::weight_from<W>(Num(static_cast<int64_t>(particles_ - i)));
  }
  return out;
}

template <class W>
bool Updater<W>::normalise(std::vector<Entry<W>>& es, std::vector<Entry<W>>& entries) {
  std::sort(es.begin(), es.end(), [](const Entry<W>& a, const Entry<W>& b) {
    if (a.s->id != b.s->id) return a.s->id < b.s->id;
    return a.ll->id < b.ll->id;
  });
  entries.clear();
  W total{};
  for (auto& e : es) {
    if (support::is_zero(e.w)) continue;
    if (!entries.empty() && entries.back().s == e.s && entries.back().ll == e.ll) {
      entries.back().w += e.w;
    } else {
      entries.push_back(e);
    }
    total += e.w;
  }
  if (entries.empty()) return false;
  resampled_last_ = false;
  if (particles_ && entries.size() > particles_) {
    resampled_last_ = true;
    entries = resample(std::move(entries));
    total = W{};
    for (auto& e : entries) total += e.w;
  }
  for (auto& e : entries) e.w /= total;
  return true;
}

template <class W>
Belief<W> Updater<W>::make(std::vector<Entry<W>> es) {
  return intern(es);
}

template <class W>
Belief<W> Updater<W>::intern(std::vector<Entry<W>>& es) {
  if (!normalise(es, probe_.entries)) return nullptr;
  size_t h = 1469598103934665603ull;
  for (auto& e : probe_.entries) {
    h = (h ^ e.s->id) * 1099511628211ull;
    h = (h ^ e.ll->id) * 1099511628211ull;
    h = (h ^ support::weight_hash(e.w)) * 1099511628211ull;
  }
  probe_.hash = h;
  auto it = table_.find(&probe_);
  if (it != table_.end()) return *it;
  BeliefNode<W>* slot;
  if (!free_.empty()) {
    slot = free_.back();
    free_.pop_back();
  } else {
    slot = &nodes_.emplace_back();
  }
  slot->entries.assign(probe_.entries.begin(), probe_.entries.end());
  slot->hash = h;
  slot->id = ++next_id_;
  table_.insert(slot);
  if (slot->id >= young_from_) young_.push_back(slot);
  return slot;
}

template <class W>
void Updater<W>::gc_open() {
  young_from_ = next_id_ + 1;
  young_.clear();
}

template <class W>
void Updater<W>::gc_close() {
  young_from_ = kClosed;
  young_.clear();
}

template <class W>
void Updater<W>::gc_mark(Belief<W> b) {
  if (!b || b->id < young_from_ || b->marked) return;
  b->marked = true;
  for (auto& en : b->entries) {
    semantics::state_gc::mark(en.s);
    ast::gc::mark(en.ll);
  }
}

template <class W>
void Updater<W>::gc_mark_from(const Num& t) {
  for (const BeliefNode<W>* b : young_)
    if (std::any_of(b->entries.begin(), b->entries.end(), [&](const Entry<W>& en) { return !(en.s->start < t); }))
      gc_mark(b);
}

template <class W>
size_t Updater<W>::gc_sweep() {
  // The memos' keys and results may be about to be freed (and their
  // addresses reused): emptied. A memo answer costs only time.
  for (auto& sl : act_memo_) sl = Slot{};
  for (auto& sl : obs_memo_) sl = Slot{};
  for (auto& sl : advance_memo_) sl.s = nullptr;
  std::erase_if(bel_cache_, [&](const auto& kv) {
    auto* b = static_cast<const BeliefNode<W>*>(kv.first.first);
    return (b->id >= young_from_ && !b->marked) || ast::gc::dead(kv.first.second);
  });
  size_t keep = 0, freed = 0;
  for (BeliefNode<W>* b : young_) {
    if (b->marked) {
      b->marked = false;
      young_[keep++] = b;
      continue;
    }
    table_.erase(b);
    b->entries.clear();
    b->id = 0;
    free_.push_back(b);
    ++freed;
  }
  young_.resize(keep);
  return freed;
}

template <class W>
Belief<W> Updater<W>::initial(const std::vector<std::pair<Num, State>>& init) {
  std::vector<Entry<W>> es;
  T kernel = ast::atom(ast::names().kernel);
  for (auto& [w, s] : init) es.push_back(Entry<W>{s, kernel, support::weight_from<W>(w)});
  return mark(make(std::move(es)), nullptr);
}

namespace {
// Process models are run without a belief (they do not appeal to beliefs);
// the engine's belief is restored however the update ends.
struct NoBelief {
  semantics::Engine& e;
  const semantics::BeliefView* saved;
  explicit NoBelief(semantics::Engine& en) : e(en), saved(en.belief()) { e.set_belief(nullptr); }
  ~NoBelief() { e.set_belief(saved); }
  NoBelief(const NoBelief&) = delete;
  NoBelief& operator=(const NoBelief&) = delete;
};
}  // namespace

template <class W>
void Updater<W>::advance_entry(const Entry<W>& en, const Num& t, std::vector<Entry<W>>& out) {
  AdvanceSlot* slot = nullptr;  // none before the memo is used
  if (++advances_ >= kAdvanceFrom) {
    if (advance_memo_.empty()) advance_memo_.resize(size_t(1) << kAdvanceBits);
    size_t h = (std::hash<const void*>()(en.s) * 31 + std::hash<const void*>()(en.ll) * 7 + t.hash()) * 0x9e3779b97f4a7c15ull;
    slot = &advance_memo_[h >> (64 - kAdvanceBits)];
    if (slot->s == en.s && slot->ll == en.ll && slot->t.identical(t)) {
      for (const AdvancedTo& r : slot->results) {
        W w = en.w;
        for (uint32_t k = 0; k < r.n; ++k) w = w * slot->factors[r.first + k];
        out.push_back(Entry<W>{r.s, r.p, w});
      }
      return;
    }
    slot->s = nullptr;  // filled only once the walk has ended without an error
    slot->results.clear();
    slot->factors.clear();
  }
  path_.clear();
  auto finish = [&](const AdvanceItem& it) {  // a result: into `out` and the slot
    State rs = semantics::with_start(it.s, t);
    out.push_back(Entry<W>{rs, it.p, it.w});
    if (!slot) return;
    auto& fs = slot->factors;
    uint32_t first = static_cast<uint32_t>(fs.size());
    for (int32_t k = it.path; k >= 0; k = path_[static_cast<size_t>(k)].second) fs.push_back(path_[static_cast<size_t>(k)].first);
    std::reverse(fs.begin() + first, fs.end());
    slot->results.push_back(AdvancedTo{rs, it.p, first, static_cast<uint32_t>(fs.size()) - first});
  };
  std::vector<AdvanceItem>& stack = stack_;
  stack.clear();  // (a walk that threw left its items)
  stack.push_back(AdvanceItem{en.ll, en.s, en.w, semantics::InstantGuard{false}, -1});
  NoBelief no_belief(e_);
  while (!stack.empty()) {
    AdvanceItem it = std::move(stack.back());
    stack.pop_back();
    for (;;) {
      semantics::Walk w = semantics::walk(e_, it.p, it.s);
      if (w.error) throw std::move(*w.error);
      it.p = w.prog;
      const semantics::Turn& tr = w.turn;
      if (tr.kind == TurnKind::Choice)
        throw RuntimeError{ast::loc_of(tr.choice), "the choice point '" + ast::show(tr.choice).substr(0, 60) +
                                                       "' is in a process model: only the controller's solve decides choices"};
      if (tr.kind == TurnKind::Done || tr.kind == TurnKind::Silent ||
          (tr.kind == TurnKind::Wait && (!tr.wake || t < *tr.wake))) {
        finish(it);
        break;
      }
      if (tr.kind == TurnKind::Wait) {
        it.s = semantics::with_start(it.s, *tr.wake);
        it.guard.new_instant();
        continue;
      }
      // Step: stop before a reply; otherwise execute (branching on prob).
      if (tr.n == 1 && tr.br[0].action && e_.is_reply(tr.br[0].action)) {
        finish(it);
        break;
      }
      for (int i = tr.n; i-- > 0;) {
        W f = support::weight_from<W>(tr.br[i].p);
        path_.emplace_back(f, it.path);
        AdvanceItem child{tr.br[i].prog, tr.br[i].s, it.w * f, it.guard, static_cast<int32_t>(path_.size()) - 1};
        if (auto err = child.guard.step(e_, child.p, child.s, nullptr, it.s->start)) throw std::move(*err);
        stack.push_back(std::move(child));
      }
      break;
    }
  }
  if (slot) {
    slot->s = en.s;
    slot->ll = en.ll;
    slot->t = t;
  }
}

template <class W>
Belief<W> Updater<W>::advance(Belief<W> b, const Num& t) {
  std::vector<Entry<W>> out;
  for (auto& en : b->entries) advance_entry(en, t, out);
  return mark(intern(out), b);
}

template <class W>
const std::vector<Entry<W>>* Updater<W>::advanced(Belief<W> b, const Num& t, Belief<W>& a) {
  if (particles_) {  // the advanced belief itself: approx_ marks what descends from a resampling
    a = advance(b, t);
    return &a->entries;
  }
  // Without particles the advanced belief is only a step on the way: its
  // entries are what make() would intern (sorted, merged, normalised), not
  // interned themselves.
  a = nullptr;
  raw_.clear();
  for (auto& en : b->entries) advance_entry(en, t, raw_);
  if (!normalise(raw_, adv_)) throw RuntimeError{{}, "internal error: a belief advanced to no configuration"};
  return &adv_;
}

template <class W>
Belief<W> Updater<W>::act(Belief<W> b, T g, const Num& t) {
  auto key = std::make_tuple(static_cast<const void*>(b), g, t);
  Slot* slot = nullptr;
  if (particles_) {
    auto it = act_cache_.find(key);
    if (it != act_cache_.end()) return it->second;
  } else {
    slot = &memo_slot(act_memo_, key);
    if (slot->full && slot->b == b && slot->g == g && slot->t.identical(t)) return slot->r;
  }
  Belief<W> a;
  const std::vector<Entry<W>>& entries = *advanced(b, t, a);
  std::vector<Entry<W>>& out = out_;
  out.clear();
  const semantics::BeliefView* saved = e_.belief();
  e_.set_belief(nullptr);
  for (auto& en : entries) out.push_back(Entry<W>{e_.apply(g, en.s), en.ll, en.w});
  e_.set_belief(saved);
  Belief<W> r = mark(intern(out), a ? a : b);
  if (slot) *slot = Slot{true, b, g, t, r};
  else act_cache_.emplace(key, r);
  return r;
}

template <class W>
std::optional<Belief<W>> Updater<W>::observe(Belief<W> b, T reply, const Num& t) {
  auto key = std::make_tuple(static_cast<const void*>(b), reply, t);
  Slot* slot = nullptr;
  if (particles_) {
    auto it = obs_cache_.find(key);
    if (it != obs_cache_.end()) {
      if (!it->second) return std::nullopt;
      return it->second;
    }
  } else {
    slot = &memo_slot(obs_memo_, key);
    if (slot->full && slot->b == b && slot->g == reply && slot->t.identical(t)) {
      if (!slot->r) return std::nullopt;
      return slot->r;
    }
  }
  Belief<W> a;
  const std::vector<Entry<W>>& entries = *advanced(b, t, a);
  std::vector<Entry<W>>& out = out_;
  out.clear();
  {
    NoBelief no_belief(e_);
    for (auto& en : entries) {
      // Keeps the entries that are about to execute exactly this reply.
      semantics::Walk w = semantics::walk(e_, en.ll, en.s);
      if (w.error) throw std::move(*w.error);
      const semantics::Turn& tr = w.turn;
      if (tr.kind == TurnKind::Step && tr.n == 1 && tr.br[0].action == reply)
        out.push_back(Entry<W>{tr.br[0].s, tr.br[0].prog, en.w});
    }
  }
  if (particles_ && approx_.count(a)) {
    W kept{};
    for (auto& en : out) kept += en.w;
    double frac = support::to_double(kept);  // a's weights sum to 1
    double eff = std::round(frac * static_cast<double>(particles_));
    if (!out.empty() && eff < static_cast<double>(particles_) / 10)
      warnings_.push_back("particle filter degenerating at t=" + t.to_string() + ": " + ast::show(reply) +
                          " was predicted by a fraction " + Num::inexact(frac).to_string() +
                          " of the particles (about " + std::to_string(static_cast<long long>(eff)) + " of " +
                          std::to_string(particles_) + "); consider more --particles");
  }
  Belief<W> r = mark(intern(out), a ? a : b);
  if (slot) *slot = Slot{true, b, reply, t, r};
  else obs_cache_.emplace(key, r);
  if (!r) return std::nullopt;
  return r;
}

template <class W>
W Updater<W>::bel(Belief<W> b, T f) {
  auto key = std::make_pair(static_cast<const void*>(b), f);
  auto it = bel_cache_.find(key);
  if (it != bel_cache_.end()) return it->second;
  const semantics::BeliefView* saved = e_.belief();
  e_.set_belief(nullptr);
  // acc / (acc + rest), not acc alone: with floating-point weights the
  // normalised weights need not add up to exactly 1, but x / (x + 0) is 1.
  W acc{}, rest{};
  try {
    for (auto& en : b->entries) {
      if (e_.holds(f, en.s))
        acc += en.w;
      else
        rest += en.w;
    }
  } catch (...) {
    e_.set_belief(saved);
    throw;
  }
  e_.set_belief(saved);
  if (support::is_zero(rest)) acc = W(1);
  else if (!support::is_zero(acc)) acc = acc / (acc + rest);
  bel_cache_.emplace(key, acc);
  return acc;
}

template class Updater<double>;
template class Updater<Rational>;

}  // namespace pg::belief
