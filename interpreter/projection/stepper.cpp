#include "projection/stepper.hpp"

#include <vector>

#include "ast/printer.hpp"
#include "support/flat_set.hpp"

#include <cmath>

namespace pg::projection {

using semantics::RuntimeError;
using semantics::TurnKind;

uint64_t config_weight(T prog) {
  // The programs running concurrently: the leaves of the withPol / conc /
  // $closedLoop tree, looking into the running head of a sequence.
  uint64_t threads = 0;
  T stack[64];
  size_t n = 0;
  std::vector<T> more;
  auto push = [&](T p) {
    if (n < 64) stack[n++] = p;
    else more.push_back(p);
  };
  push(prog);
  while (n || !more.empty()) {
    T p;
    if (!more.empty()) {
      p = more.back();
      more.pop_back();
    } else {
      p = stack[--n];
    }
    while (p->op == ast::Op::Cons) p = p->arg(0);
    if (p->arity == 2 && (p->op == ast::Op::WithPol || p->op == ast::Op::Conc || p->name == ast::names().closed_loop)) {
      push(p->arg(0));
      push(p->arg(1));
    } else {
      ++threads;
    }
  }
  return threads > 2 ? threads - 1 : 1;
}

Resolution PlainStepper::resolve_plain(const Config& c) {
  Resolution r;
  semantics::Walk w = semantics::walk(e_, c.prog, c.s);
  return from_walk(std::move(w), c, r);
}

// The configuration resolved by the absolute engine: its program made
// absolute, relative mode off (errors then read exactly as without it).
Resolution PlainStepper::resolve_absolute(const Config& c) {
  struct Off {
    semantics::Engine& e;
    bool was;
    ~Off() { e.set_relative(was); }
  } off{e_, e_.relative()};
  e_.set_relative(false);
  Config a = c;
  a.prog = e_.absolute(c.prog, c.s->start);
  return resolve_plain(a);
}

bool PlainStepper::relative_time(const Num& now) {
  static const Num kHuge(int64_t{1000000000000}), kMinusHuge(-int64_t{1000000000000});
  return now.exact() && now.compare(kHuge) < 0 && now.compare(kMinusHuge) > 0;
}

bool PlainStepper::find_cached(const Key& key, const Num& now) {
  if (cache_bits_) {
    Slot& sl = slot(key);
    if (sl.gen == cache_gen_ && sl.key == key && sl.entry.valid.contains(now)) {
      ++hits_;
      last_ = &sl.entry;
      return true;
    }
  }
  if (fp_bits_ && fp_find(key.prog, key.fl, now, fp_entry_)) {
    ++hits_;
    ++fp_hits_;
    // Kept in the plain cache too while that one pays (configurations that
    // come back: then the next answer costs no reads); where they do not
    // come back (exact projection by class) it would only be evicted.
    if (stores_ < 4096 || (hits_ - fp_hits_) * 8 >= misses_ + fp_hits_) {
      store(key, fp_entry_);
      last_ = &slot(key).entry;
    } else {
      last_ = &fp_entry_;
    }
    return true;
  }
  return false;
}

Resolution PlainStepper::resolve(const Config& c) {
  last_ = nullptr;
  if (!rel_) return resolve_plain(c);
  const Num& now = c.s->start;
  if (!relative_time(now)) return resolve_absolute(c);
  const bool cache = caching();
  Key key{c.prog, c.s->fl};
  if (cache && find_cached(key, now)) return from_cache(*last_, c);
  return resolve_miss(c, key, cache);
}

Resolution PlainStepper::resolve_fl(T prog, semantics::Fluents fl, const Num& now) {
  last_ = nullptr;
  if (!rel_ || !relative_time(now)) return resolve(Config{prog, semantics::state_at(fl, now), nullptr, 0});
  const bool cache = caching();
  Key key{prog, fl};
  if (cache && find_cached(key, now)) return from_cache_fl(*last_, fl, now);
  return resolve_miss(Config{prog, semantics::state_at(fl, now), nullptr, 0}, key, cache);
}

size_t PlainStepper::fp_hash(T prog, uint32_t shape, const std::vector<T>& values) {
  // (by ids, not addresses: the slot an entry takes must not change from run
  // to run; see slot())
  size_t h = prog->id * 0x9e3779b97f4a7c15ull ^ shape;
  for (T v : values) h = (h ^ (v ? v->id : 0)) * 0xff51afd7ed558ccdull;
  return support::fmix64(h);
}

bool PlainStepper::fp_find(T prog, semantics::Fluents fl, const Num& now, Entry& en) {
  auto* it = fp_shapes_of_.find(prog);
  if (!it || !it->second.pays()) return false;
  const domain::Domain& d = e_.domain();
  for (int k = 0; k < it->second.n; ++k) {
    const uint32_t sh = it->second.id[k];
    vals_.clear();
    for (T key : fp_shapes_[sh]) vals_.push_back(semantics::value_in(d, fl, key));
    const FpSlot& fs = fp_[fp_hash(prog, sh, vals_) >> (64 - fp_bits_)];
    if (fs.gen != fp_gen_ || fs.prog != prog || fs.shape != sh || fs.values != vals_ || !fs.valid.contains(now))
      continue;
    ++it->second.hits;
    en.valid = fs.valid;
    en.kind = fs.kind;
    en.at_prog = fs.at_prog;
    en.time_c = fs.time_c;
    en.time_k = fs.time_k;
    en.n = fs.n;
    for (int i = 0; i < fs.n; ++i)
      en.ch[i] = CachedChild{fs.ch[i].p, fs.ch[i].prog, semantics::fluents_with(d, fl, fs.ch[i].delta),
                             fs.ch[i].action};
    return true;
  }
  return false;
}

void PlainStepper::fp_clear() {
  fp_shapes_of_.clear();
  fp_shapes_.clear();
  fp_used_.clear();
  ++fp_gen_;
}

void PlainStepper::fp_store(const Config& c, const Entry& en, const semantics::ReadLog& log) {
  // The keys read, each once, in the order first read; every read must be of
  // the configuration's own state (not of a child's).
  keys_.clear();
  vals_.clear();
  for (const auto& r : log.reads) {
    if (r.s != c.s) return;
    bool seen = false;
    for (T k : keys_)
      if (k == r.key) {
        seen = true;
        break;
      }
    if (seen) continue;
    if (keys_.size() >= 64) return;  // a walk that reads much: not worth keeping
    keys_.push_back(r.key);
    vals_.push_back(r.value);
  }
  auto* it = fp_shapes_of_.find(c.prog);
  if (!it) {
    if (fp_shapes_of_.size() >= (size_t{1} << 16)) fp_clear();
    it = fp_shapes_of_.emplace(c.prog, Shapes{}).first;
  }
  Shapes& shapes = it->second;
  if (!shapes.pays()) return;
  ++shapes.stores;
  uint32_t sh = 0;
  int k = 0;
  for (; k < shapes.n; ++k)
    if (fp_shapes_[shapes.id[k]] == keys_) break;
  if (k < shapes.n) {
    sh = shapes.id[k];
  } else {
    if (shapes.n == kMaxShapes) return;
    sh = static_cast<uint32_t>(fp_shapes_.size());
    fp_shapes_.push_back(keys_);
    shapes.id[shapes.n++] = sh;
  }
  // As the plain cache: a small table first, four times as many slots while
  // more were stored than it holds.
  if (!fp_bits_ || (fp_bits_ < 16 && fp_stores_ > 2 * fp_.size())) {
    fp_bits_ = fp_bits_ ? fp_bits_ + 2 : 6;
    fp_.assign(size_t{1} << fp_bits_, FpSlot{});
    fp_used_.clear();
    fp_stores_ = 0;
    ++fp_gen_;
  }
  ++fp_stores_;
  const size_t at = fp_hash(c.prog, sh, vals_) >> (64 - fp_bits_);
  FpSlot& fs = fp_[at];
  if (fs.gen != fp_gen_) fp_used_.push_back(static_cast<uint32_t>(at));
  fs.prog = c.prog;
  fs.shape = sh;
  fs.gen = fp_gen_;
  fs.values = vals_;
  fs.valid = en.valid;
  fs.kind = en.kind;
  fs.at_prog = en.at_prog;
  fs.time_c = en.time_c;
  fs.time_k = en.time_k;
  fs.n = en.n;
  const domain::Domain& d = e_.domain();
  for (int i = 0; i < en.n; ++i) {
    fs.ch[i].p = en.ch[i].p;
    fs.ch[i].prog = en.ch[i].prog;
    fs.ch[i].action = en.ch[i].action;
    semantics::fluents_delta(d, c.s->fl, en.ch[i].fl, fs.ch[i].delta);
  }
}

// The entry's answer for c: from_cache_fl's, with the states it implies
// made and c's aux and step count carried.
Resolution PlainStepper::from_cache(const Entry& en, const Config& c) {
  Resolution r = from_cache_fl(en, c.s->fl, c.s->start);
  r.at.s = r.kind == Resolution::Jump ? semantics::with_start(c.s, r.time) : c.s;
  r.at.aux = c.aux;
  r.at.steps = c.steps;
  r.at_fl = nullptr;
  for (int i = 0; i < r.n; ++i) {
    Config& ch = r.ch[i].c;
    ch.s = r.ch_fl[i] == c.s->fl ? c.s : semantics::state_at(r.ch_fl[i], c.s->start);
    ch.aux = c.aux;
    ch.steps = c.steps;
    r.ch_fl[i] = nullptr;
  }
  return r;
}

Resolution PlainStepper::from_cache_fl(const Entry& en, semantics::Fluents fl, const Num& now) {
  Resolution r;
  r.kind = en.kind;
  r.at = Config{en.at_prog, nullptr, nullptr, 0};
  r.at_fl = fl;
  switch (en.kind) {
    case Resolution::Jump:
      r.time = en.time_c.is_zero() ? en.time_k : en.time_c == Num(1) ? now + en.time_k : en.time_c * now + en.time_k;
      break;
    case Resolution::Step:
      r.n = en.n;
      for (int i = 0; i < en.n; ++i) {
        const CachedChild& ch = en.ch[i];
        r.ch[i] = Child{ch.p, Config{ch.prog, nullptr, nullptr, 0}, ch.action};
        r.ch_fl[i] = ch.fl;
      }
      break;
    case Resolution::Final:
    case Resolution::Blocked:
    case Resolution::Error:
      break;
  }
  return r;
}

Resolution PlainStepper::resolve_miss(const Config& c, const Key& key, bool caching) {
  const Num& now = c.s->start;
  ++misses_;
  struct On {
    semantics::Engine& e;
    ~On() { e.set_relative(false); }
  } on{e_};
  e_.set_relative(true);
  e_.begin_validity(now);
  if (!caching) e_.depends_on_now();  // nothing is recorded
  // The fluents the walk reads, for the footprint cache (not with a belief
  // state: bel(F) reads the belief, which no key holds).
  const bool footprint = caching && fp_on_ && e_.belief() == nullptr;
  Resolution r;
  semantics::Walk w;
  {
    struct Log {
      ~Log() { semantics::tl_read_log = nullptr; }
    } log;
    if (footprint) {
      log_.reads.clear();
      semantics::tl_read_log = &log_;
    }
    try {
      w = semantics::walk(e_, c.prog, c.s);
    } catch (semantics::RelativeFallback&) {
      semantics::tl_read_log = nullptr;
      return resolve_absolute(c);
    }
  }
  const Num wake_c = w.turn.wake_c;
  from_walk(std::move(w), c, r);
  if (r.kind == Resolution::Error) return resolve_absolute(c);
  bool cacheable = !e_.validity().point && r.printed.empty() && r.notes.empty();
  Entry en;
  if (r.kind == Resolution::Jump) {
    Num delta = r.time - now;
    if (!delta.exact()) return resolve_absolute(c);
    T shifted = e_.shift(r.at.prog, delta);
    // The shifted program is the same at every time only for a relative wake.
    if (!(wake_c == Num(1)) && shifted != r.at.prog) cacheable = false;
    r.at.prog = shifted;
    en.time_c = wake_c;
    en.time_k = r.time - wake_c * now;
  }
  if (!cacheable) return r;
  en.valid = e_.validity();
  en.kind = r.kind;
  en.at_prog = r.at.prog;
  en.n = r.n;
  for (int i = 0; i < r.n; ++i) {
    if (!(r.ch[i].c.s->start.identical(now))) return r;  // a step that moved the clock
    en.ch[i] = CachedChild{r.ch[i].p, r.ch[i].c.prog, r.ch[i].c.s->fl, r.ch[i].action};
  }
  store(key, en);
  last_ = &slot(key).entry;
  if (footprint) fp_store(c, en, log_);
  return r;
}

void PlainStepper::prune_dead() {
  // Only the slots stored in this generation (not the whole table).
  for (uint32_t at : used_) {
    const Slot& sl = cache_[at];
    if (sl.gen != cache_gen_) continue;
    ast::gc::mark(sl.key.prog);
    semantics::state_gc::mark(sl.key.fl);
    ast::gc::mark(sl.entry.at_prog);
    for (int i = 0; i < sl.entry.n; ++i) {
      ast::gc::mark(sl.entry.ch[i].prog);
      semantics::state_gc::mark(sl.entry.ch[i].fl);
      if (sl.entry.ch[i].action) ast::gc::mark(sl.entry.ch[i].action);
    }
  }
  for (uint32_t at : fp_used_) {
    const FpSlot& fs = fp_[at];
    if (fs.gen != fp_gen_) continue;
    ast::gc::mark(fs.prog);
    for (T v : fs.values) ast::gc::mark(v);
    if (fs.at_prog) ast::gc::mark(fs.at_prog);
    for (int i = 0; i < fs.n; ++i) {
      ast::gc::mark(fs.ch[i].prog);
      if (fs.ch[i].action) ast::gc::mark(fs.ch[i].action);
      for (auto& [k, v] : fs.ch[i].delta) ast::gc::mark(k), ast::gc::mark(v);
    }
  }
  for (auto& [prog, shapes] : fp_shapes_of_) ast::gc::mark(prog);
  for (auto& keys : fp_shapes_)
    for (T k : keys) ast::gc::mark(k);
  e_.prune_dead();
}

void PlainStepper::store(const Key& k, const Entry& en) {
  // 64 slots at first (a stepper may live for a few hundred resolutions:
  // exact projection by class); four times as many while the cache answers
  // at least one resolution in four and more were stored than it holds.
  if (!cache_bits_ || (cache_bits_ < 16 && stores_ > 2 * cache_.size() && (hits_ - fp_hits_) * 4 > misses_ + fp_hits_)) {
    cache_bits_ = cache_bits_ ? cache_bits_ + 2 : 6;
    cache_.assign(size_t{1} << cache_bits_, Slot{});
    used_.clear();
    stores_ = 0;
  }
  ++stores_;
  Slot& sl = slot(k);
  if (sl.gen != cache_gen_) used_.push_back(static_cast<uint32_t>(&sl - cache_.data()));
  sl.key = k;
  sl.gen = cache_gen_;
  sl.entry = en;
}

Resolution& from_walk(semantics::Walk&& w, const Config& c, Resolution& r) {
  r.printed.insert(r.printed.end(), w.printed.begin(), w.printed.end());
  r.at = Config{w.prog, c.s, c.aux, c.steps};
  if (w.error) {
    r.kind = Resolution::Error;
    r.error = std::move(w.error);
    return r;
  }
  const semantics::Turn& t = w.turn;
  switch (t.kind) {
    case TurnKind::Done:
    case TurnKind::Silent:  // not returned by walk
      r.kind = Resolution::Final;
      return r;
    case TurnKind::Wait:
      if (!t.wake) {
        r.kind = Resolution::Blocked;
      } else {
        r.kind = Resolution::Jump;
        r.time = *t.wake;
        r.at.s = semantics::with_start(c.s, *t.wake);
      }
      return r;
    case TurnKind::Choice:
      r.kind = Resolution::Error;
      r.error = RuntimeError{ast::loc_of(t.choice), "the choice point '" + ast::show(t.choice).substr(0, 60) +
                                                       "' is outside 'solve': only solve(P, H, U) decides choices"};
      return r;
    case TurnKind::Step:
      r.kind = Resolution::Step;
      r.n = t.n;
      for (int i = 0; i < t.n; ++i)
        r.ch[i] = Child{t.br[i].p, Config{t.br[i].prog, t.br[i].s, c.aux, c.steps}, t.br[i].action};
      return r;
  }
  return r;
}

}  // namespace pg::projection
