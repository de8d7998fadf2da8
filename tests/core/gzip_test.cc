// Tests of in-memory gzip: round trips (empty, small, larger than a chunk), members read one
// after another as gzip -d reads them, a header without name or time, and damaged data as an Error.
#include "cfgail/core/gzip.h"

#include <gtest/gtest.h>

#include <string>

#include "cfgail/core/error.h"

namespace cfgail {
namespace {

TEST(GzipTest, RoundTripsAndConcatenatedMembers) {
  std::string big;
  for (int i = 0; i < 200000; ++i) big += std::to_string(i * 7919 % 10007) + ",";
  for (const std::string& text :
       {std::string(), std::string("epoch,source,d\n1,expert,0.5\n"), big}) {
    EXPECT_EQ(Gunzip(Gzip(text), "test"), text);
  }
  EXPECT_EQ(Gunzip(Gzip("first\n") + Gzip("second\n"), "test"), "first\nsecond\n");
  // gzip magic, deflate, no flags (no name), mtime 0
  const std::string header = Gzip("x").substr(0, 8);
  EXPECT_EQ(header, std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00", 8));
}

TEST(GzipTest, DamagedDataIsAnErrorNamingIt) {
  std::string data = Gzip("some text that is long enough to matter, some text");
  EXPECT_THROW(Gunzip("not gzip at all", "a.csv.gz"), Error);
  EXPECT_THROW(Gunzip(data.substr(0, data.size() / 2), "a.csv.gz"), Error);
  data[data.size() - 6] ^= 0x55;  // the CRC
  try {
    Gunzip(data, "a.csv.gz");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.csv.gz: not valid gzip data"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cfgail
