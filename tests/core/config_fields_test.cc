// The field declarations of core/config_fields.h: ranges parsed and enforced, key descriptions,
// and the member count that keeps a field from being left out of Fields.
#include "cfgail/core/config_fields.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace cfgail {
namespace {

struct Inner {
  double rate = 0.5;
  template <typename Self, typename Visit>
  static void Fields(Self& c, Visit&& visit) {
    visit("rate", c.rate, {"(0, 1]", "a share"});
  }
};

struct Example {
  int count = 3;
  std::vector<int> widths = {4, 8};
  std::string name = "x";
  bool flag = false;
  Inner inner;
  template <typename Self, typename Visit>
  static void Fields(Self& c, Visit&& visit) {
    visit("count", c.count, {"[1, 10]", "how many"});
    visit("widths", c.widths, {"[1, inf)", "layer widths", 1});
    visit("name", c.name, {"", "a name"});
    visit("flag", c.flag, {"", "a switch"});
    visit("inner", c.inner, {"", ""});
  }
};

// Example, with one member the list leaves out
struct Forgotten {
  int listed = 1;
  int unlisted = 2;
  template <typename Self, typename Visit>
  static void Fields(Self& c, Visit&& visit) {
    visit("listed", c.listed, {"", ""});
  }
};

// the message of the Error that CheckFieldRanges throws for `c`, or "" for none
std::string RangeError(const Example& c) {
  try {
    CheckFieldRanges(c, "example");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigFieldsTest, BoundsParseAndDescribeThemselves) {
  const Bounds open = ParseBounds("(0, 1)");
  EXPECT_FALSE(open.Contains(0.0));
  EXPECT_TRUE(open.Contains(0.5));
  EXPECT_FALSE(open.Contains(1.0));
  EXPECT_EQ(open.Describe(), "in (0, 1)");
  const Bounds closed = ParseBounds("[1, 1000000]");
  EXPECT_TRUE(closed.Contains(1.0));
  EXPECT_TRUE(closed.Contains(1e6));
  EXPECT_FALSE(closed.Contains(1e6 + 1));
  EXPECT_EQ(closed.Describe(), "in [1, 1000000]");
  EXPECT_EQ(ParseBounds("[0, inf)").Describe(), ">= 0");
  EXPECT_EQ(ParseBounds("(0, inf)").Describe(), "> 0");
  EXPECT_EQ(ParseBounds("[0.5, 2.5]").Describe(), "in [0.5, 2.5]");
  for (const char* bad : {"0, 1", "[0 1]", "[a, 1]", "[2, 1]", "[0, 1", "[,]"}) {
    EXPECT_THROW(ParseBounds(bad), Error) << bad;
  }
}

TEST(ConfigFieldsTest, RangesAreEnforcedWithTheKeyAndValue) {
  Example c;
  EXPECT_EQ(RangeError(c), "");
  c.count = 11;
  EXPECT_EQ(RangeError(c), "example: 'count' must be an integer in [1, 10], got 11");
  c = Example{};
  c.widths = {4, 0};
  EXPECT_EQ(RangeError(c), "example: 'widths[1]' must be an integer >= 1, got 0");
  c.widths = {};
  EXPECT_EQ(RangeError(c), "example: 'widths' must be a list of at least 1 value(s), got []");
  c = Example{};
  c.inner.rate = 0.0;
  EXPECT_EQ(RangeError(c), "example: 'inner.rate' must be in (0, 1], got 0.0");
}

TEST(ConfigFieldsTest, DescribeKeysListsEveryKeyWithItsValueHelpAndValues) {
  const std::vector<KeyDoc> keys = DescribeKeys(Example{});
  ASSERT_EQ(keys.size(), 5u);
  EXPECT_EQ(keys[0].key, "count");
  EXPECT_EQ(keys[0].value, "3");
  EXPECT_EQ(keys[0].values, "an integer in [1, 10]");
  EXPECT_EQ(keys[0].help, "how many");
  EXPECT_EQ(keys[1].value, "[4,8]");
  EXPECT_EQ(keys[1].values, "a list of integers >= 1 (at least 1)");
  EXPECT_EQ(keys[2].values, "text");
  EXPECT_EQ(keys[3].values, "true or false");
  EXPECT_EQ(keys[4].key, "inner.rate");
  EXPECT_EQ(keys[4].values, "a number in (0, 1]");
}

TEST(ConfigFieldsTest, AMemberLeftOutOfFieldsIsCounted) {
  EXPECT_EQ(CountMembers<Example>(), CountFields<Example>());
  EXPECT_EQ(CountMembers<Forgotten>(), 2u);
  EXPECT_EQ(CountFields<Forgotten>(), 1u);
}

}  // namespace
}  // namespace cfgail
