// JSON helpers over nlohmann::json: parse a file with errors that name it, and typed look-ups that
// name the missing or mistyped key.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cfgail/core/error.h"

namespace cfgail {

using Json = nlohmann::json;

// Parses `path`; throws Error naming the file on a missing file or bad JSON.
Json ReadJsonFile(const std::filesystem::path& path);

// Writes `value` (indented) atomically.
void WriteJsonFile(const std::filesystem::path& path, const Json& value);

// `defaults` overwritten by the keys of `j`; a key that `defaults` lacks is an Error naming it
// and the known keys (config files: a typo must not fall back to a default silently).
Json MergeKnownKeys(const Json& defaults, const Json& j, const std::string& where);

// value[key] as T; throws Error "<where>: key '<key>' missing" or "... expected <type>".
template <typename T>
T JsonGet(const Json& value, const std::string& key, const std::string& where) {
  if (!value.is_object() || !value.contains(key)) {
    throw Error(where + ": key '" + key + "' missing");
  }
  try {
    return value.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + ": key '" + key + "' has the wrong type (" + e.what() + ")");
  }
}

}  // namespace cfgail
