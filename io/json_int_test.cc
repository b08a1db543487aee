#include "io/json_int.h"

#include <gtest/gtest.h>

#include <limits>

namespace fls3d {
namespace {

JsonIntError Read(const char* text, int* out) {
  return IntFromJson(nlohmann::json::parse(text), out);
}

TEST(JsonIntTest, WholeNumbersInRangeAreInts) {
  int v = -1;
  EXPECT_EQ(Read("128", &v), JsonIntError::kNone);
  EXPECT_EQ(v, 128);
  EXPECT_EQ(Read("-7", &v), JsonIntError::kNone);
  EXPECT_EQ(v, -7);
  EXPECT_EQ(Read("128.0", &v), JsonIntError::kNone);
  EXPECT_EQ(v, 128);
  EXPECT_EQ(Read("2147483647", &v), JsonIntError::kNone);
  EXPECT_EQ(v, std::numeric_limits<int>::max());
  EXPECT_EQ(Read("-2147483648", &v), JsonIntError::kNone);
  EXPECT_EQ(v, std::numeric_limits<int>::min());
}

TEST(JsonIntTest, OtherValuesAreRefusedAndLeaveTheOutputAlone) {
  int v = 5;
  EXPECT_EQ(Read("2147483648", &v), JsonIntError::kOutOfRange);
  EXPECT_EQ(Read("-2147483649", &v), JsonIntError::kOutOfRange);
  EXPECT_EQ(Read("18446744073709551615", &v), JsonIntError::kOutOfRange);
  EXPECT_EQ(Read("1.1e83", &v), JsonIntError::kOutOfRange);
  EXPECT_EQ(Read("-3e9", &v), JsonIntError::kOutOfRange);
  EXPECT_EQ(Read("12.5", &v), JsonIntError::kNotAnInteger);
  EXPECT_EQ(Read("\"12\"", &v), JsonIntError::kNotANumber);
  EXPECT_EQ(Read("null", &v), JsonIntError::kNotANumber);
  EXPECT_EQ(Read("[1]", &v), JsonIntError::kNotANumber);
  EXPECT_EQ(v, 5);
  EXPECT_STREQ(JsonIntErrorText(JsonIntError::kNotAnInteger),
               "is not an integer");
}

}  // namespace
}  // namespace fls3d
