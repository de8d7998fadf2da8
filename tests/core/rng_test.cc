#include "cfgail/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cfgail {
namespace {

TEST(RngTest, SameSeedSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngTest, DifferentSeedsDiffer) {
  Rng a(1), b(2);
  EXPECT_NE(a.NextU64(), b.NextU64());
  EXPECT_NE(SplitSeed(7, 0), SplitSeed(7, 1));
  EXPECT_EQ(SplitSeed(7, 3), SplitSeed(7, 3));
}

TEST(RngTest, MomentsOfUniformAndNormal) {
  Rng rng(3);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform(-1, 3);
    ASSERT_GE(u, -1);
    ASSERT_LT(u, 3);
    su += u;
    const double z = rng.Normal(2.0, 0.5);
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 1.0, 0.01);
  const double mean = sn / n;
  EXPECT_NEAR(mean, 2.0, 0.01);
  EXPECT_NEAR(std::sqrt(sn2 / n - mean * mean), 0.5, 0.01);
}

TEST(RngTest, StateRoundTrip) {
  Rng a(9);
  a.Normal();  // leaves a cached spare
  Rng b(0);
  b.SetState(a.State());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.Normal(), b.Normal());
  EXPECT_THROW(b.SetState("garbage"), std::exception);
}

TEST(RngTest, UniformIntCoversRange) {
  Rng rng(5);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) counts[rng.UniformInt(3)]++;
  for (int c : counts) EXPECT_GT(c, 900);
}

}  // namespace
}  // namespace cfgail
