// Config structs declare their fields once: a static `Fields(self, visit)` member template calls
// visit("key", self.field) for every field, and ConfigToJson / ConfigFromJson derive the JSON
// form from it. Reading is strict: unknown keys, wrong types, fractional or out-of-range integers,
// non-finite numbers or numbers beyond float32's range, and unknown enum names are Errors naming the key and the value. Enums are
// written by name (specialise EnumNames). Nested configs (types with Fields) nest as objects.
//
//   struct Example {
//     int size = 3;
//     template <typename Self, typename Visit>
//     static void Fields(Self& c, Visit&& visit) { visit("size", c.size); }
//   };
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/core/json.h"

namespace cfgail {

// The names of enum E's values 0, 1, ..., in order: specialise with
//   template <> struct EnumNames<E> { static const std::vector<std::string>& Get(); };
template <typename E>
struct EnumNames;

// "a, b, c" of a list of names.
inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

template <typename E>
std::string EnumName(E value) {
  return EnumNames<E>::Get().at(static_cast<size_t>(value));
}

// The value named `name`; Error "<what> '<name>': expected one of a, b, c" otherwise.
template <typename E>
E ParseEnum(const std::string& name, const std::string& what) {
  const std::vector<std::string>& names = EnumNames<E>::Get();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<E>(i);
  }
  throw Error(what + " '" + name + "': expected one of " + JoinNames(names));
}

template <typename C>
Json ConfigToJson(const C& config);

namespace config_detail {

// a visitor that accepts every field, for detecting config types
struct AnyField {
  template <typename F>
  void operator()(const char*, F&) const {}
};
template <typename T, typename = void>
struct HasFields : std::false_type {};
template <typename T>
struct HasFields<T, std::void_t<decltype(T::Fields(std::declval<T&>(), AnyField{}))>>
    : std::true_type {};

template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};

[[noreturn]] inline void Fail(const std::string& where, const std::string& expected,
                              const Json& got) {
  throw Error(where + " must be " + expected + ", got " + got.dump());
}

template <typename T>
Json ToJsonValue(const T& value);

// one field's value from JSON, strictly; `name` names the config ("train config"), `path` the
// key in it ("ddpg.gamma")
template <typename T>
void FromJsonValue(const Json& j, const std::string& name, const std::string& path, T& out);

// the fields of `config` named in `j`; an unknown key is an Error listing the known ones
template <typename C>
void ReadFields(const Json& j, const std::string& name, const std::string& path, C& config) {
  const std::string where = path.empty() ? name : name + ": '" + path + "'";
  MergeKnownKeys(ConfigToJson(config), j, where);
  C::Fields(config, [&](const char* key, auto& field) {
    if (j.contains(key)) FromJsonValue(j.at(key), name, path.empty() ? key : path + "." + key, field);
  });
}

}  // namespace config_detail

// The config as a JSON object of its fields.
template <typename C>
Json ConfigToJson(const C& config) {
  Json j = Json::object();
  C::Fields(config, [&j](const char* key, const auto& field) {
    j[key] = config_detail::ToJsonValue(field);
  });
  return j;
}

// `config` with the keys of `j` read into its fields (missing keys keep their values); an unknown
// key is an Error listing the known ones. `name` names the config in errors ("train config").
template <typename C>
void ConfigFromJson(const Json& j, const std::string& name, C& config) {
  config_detail::ReadFields(j, name, "", config);
}

namespace config_detail {

template <typename T>
Json ToJsonValue(const T& value) {
  if constexpr (std::is_enum_v<T>) {
    return EnumName(value);
  } else if constexpr (HasFields<T>::value) {
    return ConfigToJson(value);
  } else {
    return Json(value);
  }
}

template <typename T>
void FromJsonValue(const Json& j, const std::string& name, const std::string& path, T& out) {
  const std::string where = name + ": '" + path + "'";
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) Fail(where, "true or false", j);
    out = j.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    // integers only: 1.9 or 1e20 are not silently truncated or wrapped
    if (!HoldsInteger<T>(j)) {
      Fail(where, "an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                      std::to_string(std::numeric_limits<T>::max()) + "]",
           j);
    }
    out = j.get<T>();
  } else if constexpr (std::is_floating_point_v<T>) {
    // the networks compute in float32: a value beyond its range would become inf there
    if (!j.is_number() || !std::isfinite(j.get<double>()) ||
        std::abs(j.get<double>()) > std::numeric_limits<float>::max()) {
      Fail(where, "a finite number within float32's range (|x| <= 3.4e38)", j);
    }
    out = j.get<T>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) Fail(where, "a string", j);
    out = j.get<std::string>();
  } else if constexpr (std::is_enum_v<T>) {
    const std::vector<std::string>& names = EnumNames<T>::Get();
    size_t i = 0;
    while (j.is_string() && i < names.size() && names[i] != j.get<std::string>()) ++i;
    if (!j.is_string() || i == names.size()) Fail(where, "one of " + JoinNames(names), j);
    out = static_cast<T>(i);
  } else if constexpr (IsVector<T>::value) {
    if (!j.is_array()) Fail(where, "a list", j);
    T values(j.size());
    for (size_t i = 0; i < j.size(); ++i) {
      FromJsonValue(j[i], name, path + "[" + std::to_string(i) + "]", values[i]);
    }
    out = std::move(values);
  } else {
    static_assert(HasFields<T>::value, "config field of an unsupported type");
    ReadFields(j, name, path, out);
  }
}

}  // namespace config_detail
}  // namespace cfgail
