// ValidateInChild: a crash, an abnormal exit or a hang of the validation pass is one clear Error
// naming the file; a pass that returns or throws normally lets the caller go on.
#include "cfgail/data/hdf5_validation.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <thread>

#include "cfgail/core/error.h"
#include "dataset_fixtures.h"

namespace cfgail::data {
namespace {

using std::chrono::milliseconds;

TEST(Hdf5ValidationTest, CrashIsAnErrorNamingTheFileAndSignal) {
  ExpectError(
      [] {
        ValidateInChild(
            "d/main_data.hdf5", [] { std::raise(SIGSEGV); }, milliseconds(5000));
      },
      {"d/main_data.hdf5: corrupt HDF5 file (validation crashed with signal 11)"});
  ExpectError(
      [] {
        ValidateInChild(
            "x.hdf5", [] { std::abort(); }, milliseconds(5000));
      },
      {"x.hdf5: corrupt HDF5 file (validation crashed with signal 6)"});
}

TEST(Hdf5ValidationTest, AbnormalExitIsAnError) {
  // a sanitizer's report ends the child this way
  ExpectError(
      [] {
        ValidateInChild(
            "x.hdf5", [] { _exit(23); }, milliseconds(5000));
      },
      {"x.hdf5: corrupt HDF5 file (validation exited with code 23)"});
}

TEST(Hdf5ValidationTest, HangIsKilledAndAnError) {
  const auto start = std::chrono::steady_clock::now();
  ExpectError(
      [] {
        ValidateInChild(
            "x.hdf5", [] { std::this_thread::sleep_for(std::chrono::hours(1)); },
            milliseconds(300));
      },
      {"x.hdf5: corrupt HDF5 file (validation timed out"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(Hdf5ValidationTest, NormalOutcomesPass) {
  EXPECT_NO_THROW(ValidateInChild(
      "x.hdf5", [] {}, milliseconds(5000)));
  // a clean Error is the parent's to report, from its own read
  EXPECT_NO_THROW(ValidateInChild(
      "x.hdf5", [] { throw Error("bad shape"); }, milliseconds(5000)));
}

}  // namespace
}  // namespace cfgail::data
