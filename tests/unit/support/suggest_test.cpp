// Unit tests of support/suggest: the edit distance and the closest name
// behind every "did you mean ...?".
#include <catch2/catch.hpp>

#include "support/suggest.hpp"

using pg::support::closest_name;
using pg::support::did_you_mean;
using pg::support::edit_distance;

TEST_CASE("edit_distance counts insertions, deletions, substitutions and transpositions", "[support][suggest]") {
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("abc", "") == 3);
  CHECK(edit_distance("delivred", "delivered") == 1);  // one insertion
  CHECK(edit_distance("loaded", "loadd") == 1);        // one deletion
  CHECK(edit_distance("waittime", "waitTime") == 1);   // one substitution
  CHECK(edit_distance("fecth", "fetch") == 1);         // one transposition
  CHECK(edit_distance("kitten", "sitting") == 3);      // the textbook example
  CHECK(edit_distance("ab", "ba") == 1);
  CHECK(edit_distance("ca", "abc") == 3);  // optimal string alignment: no edit of a transposed pair
}

TEST_CASE("closest_name: at most 2 edits and at most half the name", "[support][suggest]") {
  std::vector<std::string> names{"accuracy", "delay", "fl", "nav", "rate"};
  CHECK(closest_name("acuracy", names) == "accuracy");
  CHECK(closest_name("dealy", names) == "delay");
  CHECK(closest_name("speed", names).empty());
  CHECK(closest_name("navv", names) == "nav");  // 4 letters: up to 2 edits
  CHECK(closest_name("fll", names) == "fl");    // 3 letters: 1 edit
  CHECK(closest_name("ra", names).empty());     // 2 letters: 1 edit, "rate" is 2 away
  CHECK(closest_name("x", names).empty());      // 1 letter: never a guess
  CHECK(closest_name("rate", names).empty());   // the name itself is not a suggestion
  CHECK(closest_name("abcdefgh", {"abcdefxy", "abcdefgz"}) == "abcdefgz");  // the nearest wins
  CHECK(closest_name("abcd", {"abxd", "abcx"}) == "abxd");                  // ties: the first given
}

TEST_CASE("did_you_mean formats the suggestion or nothing", "[support][suggest]") {
  CHECK(did_you_mean("delivred", {"delivered", "start"}) == " (did you mean 'delivered'?)");
  CHECK(did_you_mean("zzz", {"delivered", "start"}).empty());
}
