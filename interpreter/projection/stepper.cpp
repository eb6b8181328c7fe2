#include "projection/stepper.hpp"

#include <vector>

#include "ast/printer.hpp"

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

Resolution PlainStepper::resolve(const Config& c) {
  last_ = nullptr;
  if (!rel_) return resolve_plain(c);
  const Num& now = c.s->start;
  // Relative arithmetic is exact: times that are not (doubles) or are huge
  // go the absolute way.
  static const Num kHuge(int64_t{1000000000000}), kMinusHuge(-int64_t{1000000000000});
  if (!now.exact() || !(now.compare(kHuge) < 0 && now.compare(kMinusHuge) > 0)) return resolve_absolute(c);
  // A cache that does not pay (configurations that never come back, as in
  // exact projection by class) is given up: resolutions are then only
  // computed, still relative.
  const bool caching = misses_ < 2048 || hits_ * 8 >= misses_;
  Key key{c.prog, c.s->fl};
  Slot* sl = caching && cache_bits_ ? &slot(key) : nullptr;
  if (sl && sl->gen == cache_gen_ && sl->key == key && sl->entry.valid.contains(now)) {
    ++hits_;
    last_ = &sl->entry;
    return from_cache(sl->entry, c);
  }
  return resolve_miss(c, key, caching);
}

Resolution PlainStepper::from_cache(const Entry& en, const Config& c) {
  const Num& now = c.s->start;
  {
    Resolution r;
    r.kind = en.kind;
    r.at = Config{en.at_prog, c.s, c.aux, c.steps};
    switch (en.kind) {
      case Resolution::Jump:
        r.time = en.time_c.is_zero() ? en.time_k : en.time_c == Num(1) ? now + en.time_k : en.time_c * now + en.time_k;
        r.at.s = semantics::with_start(c.s, r.time);
        break;
      case Resolution::Step:
        r.n = en.n;
        for (int i = 0; i < en.n; ++i) {
          const CachedChild& ch = en.ch[i];
          State cs = ch.fl == c.s->fl ? c.s : semantics::state_at(ch.fl, now);
          r.ch[i] = Child{ch.p, Config{ch.prog, cs, c.aux, c.steps}, ch.action};
        }
        break;
      case Resolution::Final:
      case Resolution::Blocked:
      case Resolution::Error:
        break;
    }
    return r;
  }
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
  Resolution r;
  semantics::Walk w;
  try {
    w = semantics::walk(e_, c.prog, c.s);
  } catch (semantics::RelativeFallback&) {
    return resolve_absolute(c);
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
  return r;
}

void PlainStepper::prune_dead() {
  for (Slot& sl : cache_) {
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
  e_.prune_dead();
}

void PlainStepper::store(const Key& k, const Entry& en) {
  // 64 slots at first (a stepper may live for a few hundred resolutions:
  // exact projection by class); four times as many while the cache answers
  // at least one resolution in four and more were stored than it holds.
  if (!cache_bits_ || (cache_bits_ < 16 && stores_ > 2 * cache_.size() && hits_ * 4 > misses_)) {
    cache_bits_ = cache_bits_ ? cache_bits_ + 2 : 6;
    cache_.assign(size_t{1} << cache_bits_, Slot{});
    stores_ = 0;
  }
  ++stores_;
  Slot& sl = slot(k);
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
