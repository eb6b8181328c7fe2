// Unit tests of belief/: belief update on the paper's ship/reject domain
// (section 5.3 of Grosskreutz & Lakemeyer; LANGUAGE.md section 6).
#include <catch2/catch.hpp>

#include <string>

#include "../support/test_helpers.hpp"
#include "belief/belief.hpp"
#include "support/weight.hpp"

using namespace pg;
using pg::support::Num;
using pg::support::Rational;
using pgtest::term;
using pgtest::World;

namespace {

std::string shipreject_text() {
  std::string path = pgtest::repo_file("programs/shipreject.pg");
  std::string text = pgtest::read_file(path);
  INFO("reading " << path);
  REQUIRE_FALSE(text.empty());
  return text;
}

// The domain of programs/shipreject.pg with an updater of weight type W.
template <class W>
struct Ship {
  World w{shipreject_text(), "shipreject.pg"};
  belief::Updater<W> u{w.eng()};
  belief::Belief<W> b0 = nullptr;
  Ship() {
    INFO(w.errors());
    REQUIRE(w.ok());
    b0 = u.initial(w.eng().initial_states());
    REQUIRE(b0 != nullptr);
  }
  W bel(belief::Belief<W> b, const char* f) { return u.bel(b, term(f)); }
  belief::Belief<W> act(belief::Belief<W> b, const char* a, int64_t t) {
    belief::Belief<W> r = u.act(b, term(a), Num(t));
    REQUIRE(r != nullptr);
    return r;
  }
  belief::Belief<W> obs(belief::Belief<W> b, const char* a, int64_t t) {
    auto r = u.observe(b, term(a), Num(t));
    INFO("observing " << a << " at " << t);
    REQUIRE(r.has_value());
    return *r;
  }
  // Starts an inspection at time t (fork it, the kernel's reply(fork, nil))
  // and observes reply(inspect, V) 10 s later.
  belief::Belief<W> inspect(belief::Belief<W> b, int64_t t, const char* reply = "reply(inspect, ok)") {
    if (t > 0) b = act(b, "send(inspect, nil)", t);
    b = act(b, "send(fork, inspect)", t);
    b = obs(b, "reply(fork, nil)", t);
    return obs(b, reply, t + 10);
  }
};

// 0.7 / (0.7 + 0.3 * 0.1^k) as an exact rational.
Rational after_k_oks(int k) {
  Rational tenth(1, 10), p(1);
  for (int i = 0; i < k; ++i) p *= tenth;
  return Rational(7, 10) / (Rational(7, 10) + Rational(3, 10) * p);
}

}  // namespace

TEMPLATE_TEST_CASE("belief: the prior Bel(fl) = 0.3", "[belief]", double, Rational) {
  Ship<TestType> sh;
  // initially(fl, [0.3 : true, 0.7 : false]): two configurations, each with kernelProc.
  CHECK(sh.b0->entries.size() == 2);
  for (auto& en : sh.b0->entries) CHECK(en.ll == term("kernelProc"));
  if constexpr (std::is_same_v<TestType, Rational>) {
    CHECK(sh.bel(sh.b0, "fl") == Rational(3, 10));
    CHECK(sh.bel(sh.b0, "neg(fl)") == Rational(7, 10));
    CHECK(sh.u.bel_num(sh.b0, term("fl")).identical(Num::ratio(3, 10)));
  } else {
    CHECK(sh.bel(sh.b0, "fl") == Approx(0.3));
    CHECK(sh.bel(sh.b0, "neg(fl)") == Approx(0.7));
  }
  CHECK(sh.bel(sh.b0, "true") == TestType(1));
  CHECK(sh.bel(sh.b0, "false") == TestType(0));
}

TEMPLATE_TEST_CASE("belief: one OK from the inspection gives Bel(neg(fl)) = 70/73", "[belief]", double, Rational) {
  Ship<TestType> sh;
  // send(fork, inspect) at 0; the kernel's reply(fork, nil) at 0; reply(inspect, ok) at 10.
  // Before the reply at 10: fl & notok 0.3*0.9 = 0.27, fl & ok 0.3*0.1 = 0.03, neg(fl) & ok 0.7.
  // Observing ok keeps 0.03 and 0.7: Bel(neg(fl)) = 0.7/0.73 = 70/73, Bel(fl) = 3/73.
  auto b = sh.inspect(sh.b0, 0);
  if constexpr (std::is_same_v<TestType, Rational>) {
    CHECK(sh.bel(b, "neg(fl)") == Rational(70, 73));
    CHECK(sh.bel(b, "fl") == Rational(3, 73));
  } else {
    CHECK(sh.bel(b, "neg(fl)") == Approx(70.0 / 73.0));
  }
  CHECK(sh.bel(b, "reg(inspect) = ok") == TestType(1));
  for (auto& en : b->entries) CHECK(en.s->start == Num(10));
}

TEMPLATE_TEST_CASE("belief: notok from the inspection gives Bel(fl) = 1", "[belief]", double, Rational) {
  Ship<TestType> sh;
  // Only the flawed world (0.27) predicts notok.
  auto b = sh.inspect(sh.b0, 0, "reply(inspect, notok)");
  CHECK(sh.bel(b, "fl") == TestType(1));
  CHECK(sh.bel(b, "neg(fl)") == TestType(0));
  CHECK(b->entries.size() == 1);
}

TEMPLATE_TEST_CASE("belief: k OKs give Bel(neg(fl)) = 0.7/(0.7 + 0.3*0.1^k)", "[belief]", double, Rational) {
  Ship<TestType> sh;
  auto b = sh.b0;
  for (int k = 1; k <= 3; ++k) {
    // Re-inspection: reset reg(inspect), fork inspect, reply(fork, nil), OK 10 s later.
    b = sh.inspect(b, 10 * (k - 1));
    INFO("k = " << k);
    Rational expected = after_k_oks(k);  // 70/73, 700/703, 7000/7003
    if constexpr (std::is_same_v<TestType, Rational>) {
      CHECK(sh.bel(b, "neg(fl)") == expected);
    } else {
      CHECK(sh.bel(b, "neg(fl)") == Approx(static_cast<double>(expected)).epsilon(1e-12));
    }
  }
  CHECK(after_k_oks(2) == Rational(700, 703));
  CHECK(after_k_oks(3) == Rational(7000, 7003));
}

TEMPLATE_TEST_CASE("belief: a reply nobody predicts is rejected and the belief kept", "[belief]", double, Rational) {
  Ship<TestType> sh;
  // Nothing was forked: no model is about to reply(inspect, ok).
  auto r = sh.u.observe(sh.b0, term("reply(inspect, ok)"), Num(0));
  CHECK_FALSE(r.has_value());
  // The belief before it is unchanged and still usable.
  CHECK(sh.bel(sh.b0, "fl") == sh.bel(sh.b0, "fl"));
  if constexpr (std::is_same_v<TestType, Rational>) CHECK(sh.bel(sh.b0, "fl") == Rational(3, 10));
  // After forking inspect: reply(inspect, maybe) is predicted by no one either.
  auto b = sh.act(sh.b0, "send(fork, inspect)", 0);
  b = sh.obs(b, "reply(fork, nil)", 0);
  CHECK_FALSE(sh.u.observe(b, term("reply(inspect, maybe)"), Num(10)).has_value());
  // ... and reply(inspect, ok) at 5 is too early (the models reply at 10).
  CHECK_FALSE(sh.u.observe(b, term("reply(inspect, ok)"), Num(5)).has_value());
  // b is still the belief from which the right observation works.
  auto ok = sh.u.observe(b, term("reply(inspect, ok)"), Num(10));
  REQUIRE(ok.has_value());
  if constexpr (std::is_same_v<TestType, Rational>) CHECK(sh.bel(*ok, "neg(fl)") == Rational(70, 73));
}

TEMPLATE_TEST_CASE("belief: the paint process, Bel(pa) = 0.95 after 30 s", "[belief]", double, Rational) {
  Ship<TestType> sh;
  auto b = sh.act(sh.b0, "send(fork, paint)", 0);
  b = sh.obs(b, "reply(fork, nil)", 0);
  // At 15: paintProc has waited 10 s, found neg(pr) and set uc; it now waits until 30.
  b = sh.act(b, "tUpdate(15)", 15);
  CHECK(sh.bel(b, "uc") == TestType(1));
  CHECK(sh.bel(b, "pa") == TestType(0));
  CHECK(sh.bel(b, "er") == TestType(0));
  for (auto& en : b->entries) CHECK(en.s->start == Num(15));
  // At 31: at 30 prob(0.95, set(pa)) ran: Bel(pa) = 19/20.
  b = sh.act(b, "tUpdate(31)", 31);
  if constexpr (std::is_same_v<TestType, Rational>) {
    CHECK(sh.bel(b, "pa") == Rational(19, 20));
  } else {
    CHECK(sh.bel(b, "pa") == Approx(0.95));
  }
  CHECK(sh.bel(b, "uc") == TestType(1));
  // fl is independent of painting: still 0.3.
  if constexpr (std::is_same_v<TestType, Rational>) CHECK(sh.bel(b, "fl") == Rational(3, 10));
  // Exactly at 30 the paint step has also happened (a wait that is due at T runs before T).
  auto b30 = sh.act(sh.act(sh.obs(sh.act(sh.b0, "send(fork, paint)", 0), "reply(fork, nil)", 0), "tUpdate(15)", 15),
                    "tUpdate(30)", 30);
  if constexpr (std::is_same_v<TestType, Rational>) CHECK(sh.bel(b30, "pa") == Rational(19, 20));
}

TEMPLATE_TEST_CASE("belief: equal beliefs are one pointer", "[belief]", double, Rational) {
  Ship<TestType> sh;
  // Two controller actions on different registers, in either order: same result, same node.
  auto b1 = sh.act(sh.act(sh.b0, "send(a, x)", 0), "send(b, y)", 0);
  auto b2 = sh.act(sh.act(sh.b0, "send(b, y)", 0), "send(a, x)", 0);
  CHECK(b1 == b2);
  // Two paths through tUpdate: 0 → 5 → 7 and 0 → 7 end in the same belief.
  auto c1 = sh.act(sh.act(sh.b0, "tUpdate(5)", 5), "tUpdate(7)", 7);
  auto c2 = sh.act(sh.b0, "tUpdate(7)", 7);
  CHECK(c1 == c2);
  // Building the same entries again gives the same pointer.
  std::vector<belief::Entry<TestType>> es(sh.b0->entries.begin(), sh.b0->entries.end());
  CHECK(sh.u.make(es) == sh.b0);
  // Unnormalised entries (all weights doubled) normalise to the same belief.
  for (auto& en : es) en.w = en.w * TestType(2);
  CHECK(sh.u.make(es) == sh.b0);
  // Entries with equal (state, ll) are merged: 0.3 split in two halves.
  std::vector<belief::Entry<TestType>> split;
  for (auto& en : sh.b0->entries) {
    split.push_back({en.s, en.ll, en.w / TestType(2)});
    split.push_back({en.s, en.ll, en.w / TestType(2)});
  }
  CHECK(sh.u.make(split) == sh.b0);
  CHECK(sh.u.make({}) == nullptr);
}

TEMPLATE_TEST_CASE("belief: entries stay bounded over 100 inspection cycles", "[belief]", double, Rational) {
  Ship<TestType> sh;
  auto b = sh.b0;
  size_t max_entries = 0;
  for (int k = 1; k <= 100; ++k) {
    b = sh.inspect(b, 10 * (k - 1));
    // After each OK: the flawed and the good world, each with its one ll-program.
    max_entries = std::max(max_entries, b->entries.size());
    INFO("cycle " << k);
    REQUIRE(b->entries.size() <= 2);
  }
  CHECK(max_entries <= 2);
  if constexpr (std::is_same_v<TestType, Rational>) {
    CHECK(sh.bel(b, "neg(fl)") == after_k_oks(100));
  } else {
    // 0.3*1e-100 is far below double resolution next to 0.7: Bel(neg(fl)) rounds to 1.
    CHECK(sh.bel(b, "neg(fl)") == Approx(1.0));
  }
}

TEMPLATE_TEST_CASE("belief: act and observe give the same belief when their memo has lost the result",
                   "[belief]", double, Rational) {
  // Without particles act and observe are memoised in a direct-mapped table
  // (256 slots each): results of later keys take the slots of earlier ones,
  // and a key whose slot was taken is computed again. That must give the
  // same interned belief, with the hand-computed weights.
  Ship<TestType> sh;
  auto first = sh.inspect(sh.b0, 0);
  CHECK(sh.inspect(sh.b0, 0) == first);  // from the memo
  // 600 inspections started at other times: 2400 other keys of act and of observe.
  for (int k = 1; k <= 600; ++k) sh.inspect(sh.b0, 20 * k);
  auto again = sh.inspect(sh.b0, 0);
  CHECK(again == first);
  // One OK: Bel(neg(fl)) = 0.7 / (0.7 + 0.3 * 0.1) = 70/73.
  if constexpr (std::is_same_v<TestType, Rational>) {
    CHECK(sh.bel(again, "neg(fl)") == Rational(70, 73));
  } else {
    CHECK(sh.bel(again, "neg(fl)") == Approx(70.0 / 73.0).epsilon(1e-15));
  }
  // And two OKs after the evictions as after none: 0.7 / (0.7 + 0.3 * 0.01) = 700/703.
  auto two = sh.inspect(again, 20);
  if constexpr (std::is_same_v<TestType, Rational>) {
    CHECK(sh.bel(two, "neg(fl)") == Rational(700, 703));
  } else {
    CHECK(sh.bel(two, "neg(fl)") == Approx(700.0 / 703.0).epsilon(1e-15));
  }
}

TEST_CASE("belief: with particles the memo is exact (a resampling is not drawn again)", "[belief]") {
  Ship<double> sh;
  sh.u.set_particles(1, 7);  // every belief of two configurations is resampled to one
  auto b = sh.act(sh.b0, "send(a, x)", 1);
  REQUIRE(b->entries.size() == 1);
  // The same key gives the belief drawn the first time, however many other keys came between.
  for (int k = 2; k <= 600; ++k) sh.act(sh.b0, "send(a, x)", k);
  CHECK(sh.act(sh.b0, "send(a, x)", 1) == b);
}
