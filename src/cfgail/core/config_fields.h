// Config structs declare their fields once: a static `Fields(self, visit)` member template calls
// visit("key", self.field, FieldSpec{range, help}) for every field, and everything else follows
// from that list: ConfigToJson / ConfigFromJson (the JSON form), CheckFieldRanges (the values
// each field takes) and DescribeKeys (`cfgail train --list-keys`). Reading is strict: unknown
// keys, wrong types, fractional or out-of-range integers, non-finite numbers or numbers beyond
// float32's range, and unknown enum names are Errors naming the key and the value. Enums are
// written by name (specialise EnumNames). Nested configs (types with Fields) nest as objects.
// CountMembers<C>() == CountFields<C>() (tests/core/config_fields_test.cc) keeps a member from
// being left out of the list.
//
//   struct Example {
//     int size = 3;
//     template <typename Self, typename Visit>
//     static void Fields(Self& c, Visit&& visit) {
//       visit("size", c.size, {"[1, 100]", "how many"});
//     }
//   };
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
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

// What a field means and the values it takes. `range` bounds a number, or each number of a list:
// "[lo, hi]" with "(" or ")" for an open end and "inf" for no bound, e.g. "(0, 1)", "[0, inf)";
// "" for none (and for text, enums and booleans). `min_items`: the fewest values a list holds.
struct FieldSpec {
  const char* range;
  const char* help;
  int min_items = 0;
};

// A range of FieldSpec, parsed; an Error for malformed text (a declaration's mistake).
struct Bounds {
  double lo, hi;
  bool lo_open, hi_open;
  bool Contains(double value) const;
  std::string Describe() const;  // ">= 0", "> 0", "in [0, 1]"
};
Bounds ParseBounds(const std::string& range);

// One `--set` key of a config, for `cfgail train --list-keys`.
struct KeyDoc {
  std::string key;     // "ddpg.gamma"
  std::string value;   // its value in the described config, as JSON
  std::string values;  // what it takes: "a number in (0, 1)", "one of relu, tanh", ...
  std::string help;
  std::string range;  // the declared range ("" for none)
};

template <typename C>
Json ConfigToJson(const C& config);

namespace config_detail {

// a visitor that accepts every field, for detecting config types
struct AnyField {
  template <typename F>
  void operator()(const char*, F&, const FieldSpec&) const {}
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
  C::Fields(config, [&](const char* key, auto& field, const FieldSpec&) {
    if (j.contains(key))
      FromJsonValue(j.at(key), name, path.empty() ? key : path + "." + key, field);
  });
}

}  // namespace config_detail

// The config as a JSON object of its fields.
template <typename C>
Json ConfigToJson(const C& config) {
  Json j = Json::object();
  C::Fields(config, [&j](const char* key, const auto& field, const FieldSpec&) {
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
      Fail(where,
           "an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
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

// a value convertible to any member type: T{AnyMember{} x N} compiles for N up to T's members
struct AnyMember {
  template <typename T>
  operator T() const;  // declared only: used in unevaluated contexts
};
template <typename T, typename Seq, typename = void>
struct BraceableWith : std::false_type {};
template <typename T, size_t... I>
struct BraceableWith<T, std::index_sequence<I...>,
                     std::void_t<decltype(T{(void(I), AnyMember{})...})>> : std::true_type {};

// the checks of one field's value against its spec; `at` is its path ("ddpg.hidden")
template <typename T>
void CheckValue(const T& value, const FieldSpec& spec, const std::string& name,
                const std::string& at);

// what a field of type T takes, in words ("a number in (0, 1)"; `plural`: "numbers in (0, 1)")
template <typename T>
std::string DescribeValues(const FieldSpec& spec, bool plural = false);

}  // namespace config_detail

// Every field of `config` (nested configs too) within its declared range and lists with at least
// their declared values; Error "<name>: '<key>' must be in [0, 1], got 1.5" otherwise.
template <typename C>
void CheckFieldRanges(const C& config, const std::string& name, const std::string& path = "") {
  C::Fields(config, [&](const char* key, const auto& field, const FieldSpec& spec) {
    config_detail::CheckValue(field, spec, name, path.empty() ? key : path + "." + key);
  });
}

// One row per key of `config`, nested keys as "a.b", in declaration order.
template <typename C>
std::vector<KeyDoc> DescribeKeys(const C& config, const std::string& path = "") {
  std::vector<KeyDoc> keys;
  C::Fields(config, [&](const char* key, const auto& field, const FieldSpec& spec) {
    using T = std::decay_t<decltype(field)>;
    const std::string at = path.empty() ? key : path + "." + key;
    if constexpr (config_detail::HasFields<T>::value) {
      for (KeyDoc& doc : DescribeKeys(field, at)) keys.push_back(std::move(doc));
    } else {
      keys.push_back({at, config_detail::ToJsonValue(field).dump(),
                      config_detail::DescribeValues<T>(spec), spec.help, spec.range});
    }
  });
  return keys;
}

// The number of data members of the aggregate C, found at compile time.
template <typename C, size_t N = 0>
constexpr size_t CountMembers() {
  if constexpr (config_detail::BraceableWith<C, std::make_index_sequence<N + 1>>::value) {
    return CountMembers<C, N + 1>();
  } else {
    return N;
  }
}

// The number of fields C::Fields visits.
template <typename C>
size_t CountFields() {
  size_t n = 0;
  const C config{};
  C::Fields(config, [&n](const char*, const auto&, const FieldSpec&) { ++n; });
  return n;
}

namespace config_detail {

template <typename T>
void CheckValue(const T& value, const FieldSpec& spec, const std::string& name,
                const std::string& at) {
  const std::string where = name + ": '" + at + "'";
  if constexpr (HasFields<T>::value) {
    CheckFieldRanges(value, name, at);
  } else if constexpr (IsVector<T>::value) {
    if (value.size() < static_cast<size_t>(spec.min_items)) {
      Fail(where, "a list of at least " + std::to_string(spec.min_items) + " value(s)",
           ToJsonValue(value));
    }
    for (size_t i = 0; i < value.size(); ++i) {
      CheckValue(value[i], spec, name, at + "[" + std::to_string(i) + "]");
    }
  } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    if (*spec.range == '\0') return;
    const Bounds bounds = ParseBounds(spec.range);
    if (!bounds.Contains(static_cast<double>(value))) {
      Fail(where, (std::is_integral_v<T> ? "an integer " : "") + bounds.Describe(), Json(value));
    }
  }
}

template <typename T>
std::string DescribeValues(const FieldSpec& spec, bool plural) {
  const std::string bounds = *spec.range == '\0' ? "" : " " + ParseBounds(spec.range).Describe();
  if constexpr (IsVector<T>::value) {
    std::string text = "a list of " + DescribeValues<typename T::value_type>(spec, true);
    if (spec.min_items > 0) text += " (at least " + std::to_string(spec.min_items) + ")";
    return text;
  } else if constexpr (std::is_same_v<T, bool>) {
    return "true or false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return "text";
  } else if constexpr (std::is_enum_v<T>) {
    return "one of " + JoinNames(EnumNames<T>::Get());
  } else if constexpr (std::is_integral_v<T>) {
    return (plural ? "integers" : "an integer") + bounds;
  } else {
    static_assert(std::is_floating_point_v<T>, "config field of an unsupported type");
    return (plural ? "numbers" : "a number") + bounds;
  }
}

}  // namespace config_detail
}  // namespace cfgail
