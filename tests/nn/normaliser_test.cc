#include "cfgail/nn/normaliser.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cfgail/core/error.h"

namespace cfgail::nn {
namespace {

TEST(NormaliserTest, MeanAndStdMatchHandValues) {
  // dim 0: 1, 2, 3, 6 -> mean 3, var (4+1+0+9)/4 = 3.5; dim 1 constant -> std floored at eps
  Normaliser norm(2);
  const float data[] = {1, 5, 2, 5, 3, 5, 6, 5};
  norm.Update(data, 2);
  norm.Update(data + 4, 2);
  EXPECT_DOUBLE_EQ(norm.Count(), 4.0);
  EXPECT_DOUBLE_EQ(norm.Mean()[0], 3.0);
  EXPECT_NEAR(norm.Std()[0], std::sqrt(3.5), 1e-12);
  EXPECT_DOUBLE_EQ(norm.Mean()[1], 5.0);
  EXPECT_DOUBLE_EQ(norm.Std()[1], 0.01);
  float out[2];
  const float x[] = {4.0f, 5.0f};
  norm.Normalise(x, 1, out);
  EXPECT_NEAR(out[0], 1.0 / std::sqrt(3.5), 1e-6);
  EXPECT_FLOAT_EQ(out[1], 0.0f);
}

TEST(NormaliserTest, EmptyNormaliserIsIdentityWithinClip) {
  Normaliser norm(1);
  const float x[] = {0.5f, -7.0f};
  float out[2];
  norm.Normalise(x, 2, out);
  EXPECT_FLOAT_EQ(out[0], 0.5f);
  EXPECT_FLOAT_EQ(out[1], -5.0f);
}

TEST(NormaliserTest, ClipsRawThenNormalised) {
  NormaliserConfig config;
  config.clip_raw = 10.0;
  config.clip_range = 3.0;
  Normaliser norm(1, config);
  // the raw 1000 enters the sums as 10: mean (0 + 10) / 2 = 5, std 5
  const float data[] = {0.0f, 1000.0f};
  norm.Update(data, 2);
  EXPECT_DOUBLE_EQ(norm.Mean()[0], 5.0);
  EXPECT_DOUBLE_EQ(norm.Std()[0], 5.0);
  const float x[] = {1e6f, -1e6f, 7.5f};
  float out[3];
  norm.Normalise(x, 3, out);
  EXPECT_FLOAT_EQ(out[0], 1.0f);   // raw clip to 10 -> (10 - 5) / 5
  EXPECT_FLOAT_EQ(out[1], -3.0f);  // raw clip to -10 -> -3, then normalised clip at -3
  EXPECT_FLOAT_EQ(out[2], 0.5f);
}

TEST(NormaliserTest, NormaliseMayAlias) {
  Normaliser norm(1);
  float data[] = {2.0f, 4.0f};
  norm.Update(data, 2);
  norm.Normalise(data, 2, data);
  EXPECT_FLOAT_EQ(data[0], -1.0f);
  EXPECT_FLOAT_EQ(data[1], 1.0f);
}

TEST(NormaliserTest, StateRoundTripsExactly) {
  Normaliser a(3);
  const float data[] = {0.1f, 0.2f, 0.3f, 1.7f, -2.9f, 1e-3f, 3.14159f, 2.71828f, -0.5f};
  a.Update(data, 3);
  Normaliser b(3);
  b.SetState(Json::parse(a.State().dump()));
  EXPECT_EQ(b.Count(), a.Count());
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(b.Mean()[d], a.Mean()[d]);
    EXPECT_EQ(b.Std()[d], a.Std()[d]);
  }
}

TEST(NormaliserTest, StateOfOtherDimensionIsAnError) {
  Normaliser a(3), b(4);
  EXPECT_THROW(b.SetState(a.State()), Error);
  Json broken = a.State();
  broken.erase("sumsq");
  try {
    a.SetState(broken);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sumsq"), std::string::npos);
  }
}

}  // namespace
}  // namespace cfgail::nn
