#include "util/fnv1a.h"

#include <gtest/gtest.h>

namespace fls3d {
namespace {

// The reference values of FNV-1a 64 (Fowler, Noll and Vo's test suite).
TEST(Fnv1aTest, MatchesTheReferenceValues) {
  Fnv1a empty;
  EXPECT_EQ(empty.Hex(), "cbf29ce484222325");
  Fnv1a a;
  a.Add("a");
  EXPECT_EQ(a.value(), 0xaf63dc4c8601ec8cULL);
  Fnv1a foobar;
  foobar.Add("foo");
  foobar.Add("bar");  // incremental: the same as one Add("foobar")
  EXPECT_EQ(foobar.Hex(), "85944171f73967e8");
}

TEST(Fnv1aTest, FieldsDoNotRunIntoEachOther) {
  Fnv1a ab_c, a_bc;
  ab_c.AddField("x", "ab");
  ab_c.AddField("y", "c");
  a_bc.AddField("x", "a");
  a_bc.AddField("y", "bc");
  EXPECT_NE(ab_c.value(), a_bc.value());
}

}  // namespace
}  // namespace fls3d
