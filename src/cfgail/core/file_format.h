// core/file_format: the version of each JSON file format cfgail writes, and one migration per
// version step. A file carries "format_version" (a file without it is version 0, as every file
// written before versions was); a reader takes it up to the current version one step at a time
// and refuses a version newer than this build writes, so old runs and datasets keep reading and
// the compatibility of each format lives in one place.
#pragma once

#include <string>
#include <vector>

#include "cfgail/core/json.h"

namespace cfgail {

struct FileFormat {
  const char* name;  // "config.json", shown in errors
  // migrations[v] takes a JSON object of version v to version v + 1; this build writes
  // version migrations.size()
  std::vector<void (*)(Json& file)> migrations;
  int Version() const { return static_cast<int>(migrations.size()); }
};

// `file` (a JSON object) at format.Version(), without its "format_version" key; Error naming
// `where` for a version that is not an integer in [0, Version()].
Json Migrate(Json file, const FileFormat& format, const std::string& where);

// `file` with "format_version": format.Version(), as this build writes it.
Json Versioned(Json file, const FileFormat& format);

}  // namespace cfgail
