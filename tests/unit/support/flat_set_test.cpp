// Unit tests of support::FlatSet, the intern tables' hash set: removal one by
// one (backward-shift deletion) and in bulk (erase_if), checked against a
// std::set of what must remain, with hashes chosen to collide and to wrap
// around the end of the table.
#include <catch2/catch.hpp>

#include <cstdint>
#include <set>
#include <vector>

#include "support/flat_set.hpp"

using pg::support::FlatSet;

namespace {

struct Item {
  uint64_t hash;
  int value;
};

// Every element of `all` is found exactly when it is in `in`.
void check(const FlatSet<const Item*>& s, const std::vector<Item>& all, const std::set<int>& in) {
  CHECK(s.size() == in.size());
  for (const Item& it : all) {
    const Item* f = s.find(it.hash, [&](const Item* x) { return x == &it; });
    INFO("value " << it.value);
    CHECK((f == &it) == (in.count(it.value) == 1));
  }
}

}  // namespace

TEST_CASE("flat set: erase one by one keeps every other element findable", "[support][flat_set]") {
  // 300 items whose hashes fall on 8 home slots (long probe runs), some of
  // them on the last slots of the table so that runs wrap around.
  std::vector<Item> all;
  for (int i = 0; i < 300; ++i) {
    uint64_t home = (i % 8 == 7) ? ~uint64_t{0} - static_cast<uint64_t>(i % 3) : static_cast<uint64_t>(i % 8);
    all.push_back(Item{home, i});
  }
  FlatSet<const Item*> s;
  std::set<int> in;
  for (const Item& it : all) s.insert(it.hash, &it), in.insert(it.value);
  check(s, all, in);
  // Every third (i = 2 mod 3, last first), then the even ones of the rest.
  for (int i = 299; i >= 0; i -= 3) s.erase(all[i].hash, &all[i]), in.erase(i);
  check(s, all, in);
  for (int i = 0; i < 300; ++i)
    if (in.count(i) && i % 2 == 0) s.erase(all[i].hash, &all[i]), in.erase(i);
  check(s, all, in);
  // Re-inserting those of the first round finds them again.
  for (int i = 2; i < 300; i += 3) s.insert(all[i].hash, &all[i]), in.insert(i);
  check(s, all, in);
  // Emptied completely.
  for (int i = 0; i < 300; ++i)
    if (in.count(i)) s.erase(all[i].hash, &all[i]), in.erase(i);
  check(s, all, in);
  CHECK(s.size() == 0);
}

TEST_CASE("flat set: erase_if rebuilds in place and after shrinking", "[support][flat_set]") {
  std::vector<Item> all;
  for (int i = 0; i < 5000; ++i) all.push_back(Item{static_cast<uint64_t>(i) * 0x9e3779b97f4a7c15ull, i});
  FlatSet<const Item*> s;
  std::set<int> in;
  for (const Item& it : all) s.insert(it.hash, &it), in.insert(it.value);
  // A few removed: the arrays keep their size.
  CHECK(s.erase_if([](const Item* x) { return x->value % 100 == 0; }) == 50);
  for (int i = 0; i < 5000; i += 100) in.erase(i);
  check(s, all, in);
  // Nearly all removed: the table shrinks to fit.
  CHECK(s.erase_if([](const Item* x) { return x->value >= 10; }) == in.size() - 9);
  in = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  check(s, all, in);
  for (int i = 10; i < 5000; ++i) s.insert(all[i].hash, &all[i]), in.insert(i);
  check(s, all, in);
}
