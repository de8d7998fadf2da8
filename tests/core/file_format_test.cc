// core/file_format: a file of any older version is migrated step by step, in order, to the
// current one; a newer or malformed version is refused by name.
#include "cfgail/core/file_format.h"

#include <gtest/gtest.h>

#include <string>

#include "cfgail/core/error.h"

namespace cfgail {
namespace {

void StepOne(Json& j) { j["steps"].push_back(1); }
void StepTwo(Json& j) { j["steps"].push_back(2); }

const FileFormat kFormat{"example.json", {&StepOne, &StepTwo}};

std::string ErrorOf(const Json& file) {
  try {
    Migrate(file, kFormat, "f.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FileFormatTest, OlderFilesAreMigratedInOrder) {
  EXPECT_EQ(kFormat.Version(), 2);
  // no version: 0, every step
  EXPECT_EQ(Migrate(Json{{"steps", Json::array()}}, kFormat, "f.json"), (Json{{"steps", {1, 2}}}));
  EXPECT_EQ(Migrate(Json{{"format_version", 1}, {"steps", Json::array()}}, kFormat, "f.json"),
            (Json{{"steps", {2}}}));
  // the current version: no step, and the version key gone
  EXPECT_EQ(Migrate(Json{{"format_version", 2}, {"a", 3}}, kFormat, "f.json"), (Json{{"a", 3}}));
  EXPECT_EQ(Versioned(Json{{"a", 3}}, kFormat), (Json{{"a", 3}, {"format_version", 2}}));
}

TEST(FileFormatTest, NewerAndMalformedVersionsAreRefused) {
  EXPECT_EQ(ErrorOf({{"format_version", 3}}),
            "f.json: example.json format 3 is newer than this cfgail reads (2): use the cfgail "
            "that wrote it or a newer one");
  EXPECT_EQ(ErrorOf({{"format_version", -1}}),
            "f.json: 'format_version' must be an integer >= 0, got -1");
  EXPECT_EQ(ErrorOf({{"format_version", "1"}}),
            "f.json: 'format_version' must be an integer >= 0, got \"1\"");
  EXPECT_EQ(ErrorOf({{"format_version", 1.5}}),
            "f.json: 'format_version' must be an integer >= 0, got 1.5");
  EXPECT_EQ(ErrorOf(Json::array()), "f.json: expected a JSON object");
}

}  // namespace
}  // namespace cfgail
