#include "cfgail/core/json.h"

#include "cfgail/core/files.h"

namespace cfgail {

Json ReadJsonFile(const std::filesystem::path& path) {
  const std::string text = ReadFile(path);
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

void WriteJsonFile(const std::filesystem::path& path, const Json& value) {
  WriteFileAtomic(path, value.dump(2) + "\n");
}

}  // namespace cfgail
