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

Json MergeKnownKeys(const Json& defaults, const Json& j, const std::string& where) {
  if (!j.is_object()) throw Error(where + ": expected a JSON object");
  Json merged = defaults;
  for (const auto& [key, value] : j.items()) {
    if (!defaults.contains(key)) {
      std::string known;
      for (const auto& [name, unused] : defaults.items())
        known += (known.empty() ? "" : ", ") + name;
      throw Error(where + ": unknown key '" + key + "' (expected one of " + known + ")");
    }
    merged[key] = value;
  }
  return merged;
}

}  // namespace cfgail
