// JSON helpers over nlohmann::json: parse a file with errors that name it, and typed look-ups that
// name the missing or mistyped key.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>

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

// Whether the JSON number `v` is an integer that T holds (no fraction, no narrowing).
template <typename T>
bool HoldsInteger(const Json& v) {
  if (!v.is_number_integer()) return false;
  const auto max = static_cast<uint64_t>(std::numeric_limits<T>::max());
  if (v.is_number_unsigned()) return v.get<uint64_t>() <= max;
  const int64_t x = v.get<int64_t>();
  if (x >= 0) return static_cast<uint64_t>(x) <= max;
  return std::is_signed_v<T> && x >= static_cast<int64_t>(std::numeric_limits<T>::min());
}

// value[key] as T; throws Error "<where>: key '<key>' missing" or "... has the wrong type". An
// integer T takes only an integer in its range ("epoch": 1.5 or 1e12 is an Error, not 1 or a
// wrapped number); a floating T only a finite number in its range.
template <typename T>
T JsonGet(const Json& value, const std::string& key, const std::string& where) {
  if (!value.is_object() || !value.contains(key)) {
    throw Error(where + ": key '" + key + "' missing");
  }
  const Json& v = value.at(key);
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    if (!HoldsInteger<T>(v)) {
      throw Error(where + ": key '" + key + "' must be an integer from " +
                  std::to_string(std::numeric_limits<T>::min()) + " to " +
                  std::to_string(std::numeric_limits<T>::max()) + ", got " + v.dump());
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!v.is_number() || !std::isfinite(v.get<double>()) ||
        std::abs(v.get<double>()) > std::numeric_limits<T>::max()) {
      throw Error(where + ": key '" + key + "' must be a finite number, got " + v.dump());
    }
  }
  try {
    return v.get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + ": key '" + key + "' has the wrong type (" + e.what() + ")");
  }
}

}  // namespace cfgail
