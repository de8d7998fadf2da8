#include "cfgail/core/file_format.h"

#include "cfgail/core/error.h"

namespace cfgail {

Json Migrate(Json file, const FileFormat& format, const std::string& where) {
  if (!file.is_object()) throw Error(where + ": expected a JSON object");
  int version = 0;
  if (file.contains("format_version")) {
    const Json& v = file["format_version"];
    if (!HoldsInteger<int>(v) || v.get<int>() < 0) {
      throw Error(where + ": 'format_version' must be an integer >= 0, got " + v.dump());
    }
    version = v.get<int>();
    if (version > format.Version()) {
      throw Error(where + ": " + format.name + " format " + std::to_string(version) +
                  " is newer than this cfgail reads (" + std::to_string(format.Version()) +
                  "): use the cfgail that wrote it or a newer one");
    }
    file.erase("format_version");
  }
  for (; version < format.Version(); ++version) format.migrations[version](file);
  return file;
}

Json Versioned(Json file, const FileFormat& format) {
  file["format_version"] = format.Version();
  return file;
}

}  // namespace cfgail
