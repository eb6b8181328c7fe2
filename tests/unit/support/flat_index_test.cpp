// Unit tests of support::FlatIndex::erase, which the exact driver uses to
// take the configurations of roots that have gone out of a carried
// time-point graph (projection/exact_carry.cpp): backward-shift deletion with
// hashes chosen to collide (long probe runs), checked against a std::map of
// what must remain; an erased key is not found, not even after the table
// grows, and inserting it again makes a new entry; the numbers of the others
// never change.
#include <catch2/catch.hpp>

#include <cstdint>
#include <map>

#include "support/flat_map.hpp"

using pg::support::FlatIndex;

namespace {

// Five hashes for all keys: runs of dozens of keys on the same home slots.
struct FewHashes {
  size_t operator()(uint64_t k) const { return k % 5; }
};

void check(const FlatIndex<uint64_t, FewHashes>& ix, uint64_t upto, const std::map<uint64_t, int>& in) {
  for (uint64_t k = 0; k < upto; ++k) {
    INFO("key " << k);
    auto it = in.find(k);
    CHECK(ix.find(k) == (it == in.end() ? -1 : it->second));
  }
}

}  // namespace

TEST_CASE("flat index: erase keeps the other entries and their numbers", "[support][flat_index]") {
  FlatIndex<uint64_t, FewHashes> ix;
  std::map<uint64_t, int> in;
  for (uint64_t k = 0; k < 300; ++k) {
    auto [i, fresh] = ix.insert(k);
    REQUIRE(fresh);
    in[k] = i;
  }
  check(ix, 400, in);
  // Every third (the last first), then the even ones of the rest.
  for (uint64_t k = 300; k-- > 0;)
    if (k % 3 == 2) ix.erase(static_cast<size_t>(in[k])), in.erase(k);
  check(ix, 400, in);
  for (uint64_t k = 0; k < 300; ++k)
    if (in.count(k) && k % 2 == 0) ix.erase(static_cast<size_t>(in[k])), in.erase(k);
  check(ix, 400, in);
  // An erased key inserted again is a new entry, numbered after all others;
  // at(i) of an erased entry still names its key.
  auto [i, fresh] = ix.insert(2);
  CHECK(fresh);
  CHECK(i == 300);
  in[2] = i;
  CHECK(ix.at(5) == 5);  // (5 = 2 mod 3: erased)
  check(ix, 400, in);
  // The table grows (rehash): the erased keys stay out.
  for (uint64_t k = 1000; k < 3000; ++k) in[k] = ix.insert(k).first;
  check(ix, 3000, in);
  // A present key is found, not inserted again.
  auto [j, again] = ix.insert(1);
  CHECK_FALSE(again);
  CHECK(j == in[1]);
  // Emptied by erase: nothing is found; clear() starts afresh.
  for (auto& [k, n] : in) ix.erase(static_cast<size_t>(n));
  in.clear();
  check(ix, 3000, in);
  ix.clear();
  CHECK(ix.size() == 0);
  CHECK(ix.insert(7).first == 0);
  CHECK(ix.find(7) == 0);
}
