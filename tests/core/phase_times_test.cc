// PhaseTimes: exclusive times of nested phases, calls counted, nothing recorded when none is
// installed.
#include "cfgail/core/phase_times.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace cfgail {
namespace {

void Sleep(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

TEST(PhaseTimesTest, NestedPhasesAreExclusive) {
  PhaseTimes times;
  PhaseTimes* previous = InstallPhaseTimes(&times);
  const auto start = std::chrono::steady_clock::now();
  {
    ScopedPhase outer("outer");
    Sleep(20);
    for (int i = 0; i < 2; ++i) {
      ScopedPhase inner("inner");
      Sleep(30);
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  InstallPhaseTimes(previous);
  const auto& totals = times.Totals();
  ASSERT_EQ(totals.size(), 2u);
  EXPECT_EQ(totals.at("outer").calls, 1);
  EXPECT_EQ(totals.at("inner").calls, 2);
  // the outer phase holds its own 20 ms, not the inner 60 ms; together they cover the wall time
  EXPECT_GE(totals.at("inner").seconds, 0.060);
  EXPECT_GE(totals.at("outer").seconds, 0.020);
  EXPECT_LT(totals.at("outer").seconds, 0.050);
  EXPECT_NEAR(totals.at("outer").seconds + totals.at("inner").seconds, wall, 0.005);
}

TEST(PhaseTimesTest, NothingRecordedWithoutASink) {
  PhaseTimes times;
  { ScopedPhase phase("before"); }
  PhaseTimes* previous = InstallPhaseTimes(&times);
  InstallPhaseTimes(previous);
  { ScopedPhase phase("after"); }
  EXPECT_TRUE(times.Totals().empty());
  EXPECT_EQ(InstallPhaseTimes(nullptr), nullptr);
}

}  // namespace
}  // namespace cfgail
