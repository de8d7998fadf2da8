#include "cfgail/data/minari_metadata.h"

#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <vector>

#include "cfgail/core/error.h"

namespace cfgail::data {
namespace {

using OrderedJson = nlohmann::ordered_json;

constexpr double kInf = std::numeric_limits<double>::infinity();
// the version suffix the project's tasks carry in Gymnasium-Robotics
constexpr const char* kSpecVersion = "-v4";
constexpr const char* kObservationKeys[] = {"achieved_goal", "desired_goal", "observation"};

// Python's json.dumps(value): ", " and ": " separators, non-finite floats as bare tokens
void AppendPythonJson(const OrderedJson& value, std::string& out) {
  if (value.is_object()) {
    out += "{";
    bool first = true;
    for (const auto& [key, item] : value.items()) {
      out += (first ? "" : ", ") + OrderedJson(key).dump() + ": ";
      AppendPythonJson(item, out);
      first = false;
    }
    out += "}";
  } else if (value.is_array()) {
    out += "[";
    for (size_t i = 0; i < value.size(); ++i) {
      if (i > 0) out += ", ";
      AppendPythonJson(value[i], out);
    }
    out += "]";
  } else if (value.is_number_float() && !std::isfinite(value.get<double>())) {
    const double number = value.get<double>();
    out += std::isnan(number) ? "NaN" : (number > 0 ? "Infinity" : "-Infinity");
  } else {
    out += value.dump();
  }
}

std::string PythonJsonDumps(const OrderedJson& value) {
  std::string out;
  AppendPythonJson(value, out);
  return out;
}

// parses a JSON-encoded string that may hold Python's bare NaN/Infinity (quoted before parsing)
Json ParseEncoded(const Json& metadata, const std::string& key, const std::string& where) {
  const std::string text = JsonGet<std::string>(metadata, key, where);
  std::string quoted;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    quoted += c;
    if (in_string) {
      if (c == '\\' && i + 1 < text.size()) quoted += text[++i];
      if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    for (const std::string token : {"-Infinity", "Infinity", "NaN"}) {
      if (text.compare(i, token.size(), token) == 0) {
        quoted.back() = '"';
        quoted += token + "\"";
        i += token.size() - 1;
        break;
      }
    }
  }
  try {
    return Json::parse(quoted);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(where + ": key '" + key + "' is not a JSON-encoded string (" + e.what() + ")");
  }
}

// Gymnasium's serialisation of Box(low, high, shape=(dim,), dtype)
OrderedJson BoxSpace(int dim, double low, double high, const char* dtype) {
  OrderedJson box;
  box["type"] = "Box";
  box["dtype"] = dtype;
  box["shape"] = OrderedJson::array({dim});
  box["low"] = std::vector<double>(dim, low);
  box["high"] = std::vector<double>(dim, high);
  return box;
}

// the dimension of a one-dimensional Box; `what` names it in errors
int BoxDim(const Json& space, const std::string& what) {
  const bool is_box = space.is_object() && space.value("type", "") == "Box";
  const Json shape = is_box ? space.value("shape", Json()) : Json();
  if (!shape.is_array() || shape.size() != 1 || !shape[0].is_number_integer() ||
      shape[0].get<int>() <= 0) {
    throw Error(what + ": expected a Box of shape [dim], got " + space.dump());
  }
  return shape[0].get<int>();
}

// the project's tasks: Gymnasium-Robotics' entry point and the observation size (goals 3,
// actions 4)
struct Task {
  const char* entry_point;
  int obs_dim;
};
const std::map<std::string, Task>& Tasks() {
  static const std::map<std::string, Task> kTasks = {
      {"FetchReach", {"gymnasium_robotics.envs.fetch.reach:MujocoFetchReachEnv", 10}},
      {"FetchPush", {"gymnasium_robotics.envs.fetch.push:MujocoFetchPushEnv", 25}},
      {"FetchSlide", {"gymnasium_robotics.envs.fetch.slide:MujocoFetchSlideEnv", 25}},
      {"FetchPickAndPlace",
       {"gymnasium_robotics.envs.fetch.pick_and_place:MujocoFetchPickAndPlaceEnv", 25}}};
  return kTasks;
}
constexpr int kTaskGoalDim = 3;
constexpr int kTaskActionDim = 4;
constexpr const char* kWriter = "cfgail";

// Gymnasium-Robotics' registration of the project's tasks
OrderedJson EnvSpecJson(const DatasetInfo& info) {
  const auto entry = Tasks().find(info.env_name);
  OrderedJson spec;
  spec["id"] = EnvSpecId(info.env_name);
  spec["entry_point"] =
      entry == Tasks().end() ? OrderedJson() : OrderedJson(entry->second.entry_point);
  spec["reward_threshold"] = nullptr;
  spec["nondeterministic"] = false;
  spec["max_episode_steps"] = info.max_episode_steps;
  spec["order_enforce"] = true;
  spec["disable_env_checker"] = false;
  spec["kwargs"] = {{"reward_type", "sparse"}};
  spec["additional_wrappers"] = OrderedJson::array();
  spec["vector_entry_point"] = nullptr;
  return spec;
}

// Minari stores one author as a string and several as a list
std::string AuthorFromJson(const Json& metadata, const std::string& where) {
  if (!metadata.contains("author") || metadata["author"].is_null()) return "";
  if (!metadata["author"].is_array()) return JsonGet<std::string>(metadata, "author", where);
  std::string authors;
  for (const Json& name : metadata["author"]) {
    if (!name.is_string()) throw Error(where + ": key 'author' expected strings");
    authors += (authors.empty() ? "" : "; ") + name.get<std::string>();
  }
  return authors;
}

// the optional main_data_sha256: 64 lowercase hex digits, or "" when the key is absent
std::string Sha256FromJson(const Json& metadata, const std::string& where) {
  if (!metadata.contains("main_data_sha256")) return "";
  const std::string digest = JsonGet<std::string>(metadata, "main_data_sha256", where);
  if (digest.size() != 64 || digest.find_first_not_of("0123456789abcdef") != std::string::npos) {
    throw Error(where + ": key 'main_data_sha256' expected 64 hex digits, got '" + digest + "'");
  }
  return digest;
}

}  // namespace

std::string EnvSpecId(const std::string& env_name) { return env_name + kSpecVersion; }

std::string EnvNameFromSpecId(const std::string& spec_id) {
  // "FetchPush-v4" (Gymnasium-Robotics) or "cfgail/FetchPush-v0" (cfgail's Gymnasium envs)
  static const std::regex kVersioned("(?:cfgail/)?(.+)-v[0-9]+");
  std::smatch match;
  return std::regex_match(spec_id, match, kVersioned) ? match[1].str() : spec_id;
}

Json MetadataToJson(const Metadata& metadata, double dataset_size_mb) {
  const DatasetInfo& info = metadata.info;
  // the Dict subspaces in Gymnasium's sorted key order
  OrderedJson observation_space = {{"type", "Dict"}, {"subspaces", OrderedJson::object()}};
  const int dims[] = {info.goal_dim, info.goal_dim, info.obs_dim};
  for (int i = 0; i < 3; ++i) {
    observation_space["subspaces"][kObservationKeys[i]] = BoxSpace(dims[i], -kInf, kInf, "float64");
  }
  const OrderedJson action_space = BoxSpace(info.action_dim, -1.0, 1.0, "float32");
  return Json{{"dataset_id", info.dataset_id},
              {"minari_version", kMinariVersion},
              {"total_episodes", metadata.total_episodes},
              {"total_steps", metadata.total_steps},
              {"data_format", "hdf5"},
              {"observation_space", PythonJsonDumps(observation_space)},
              {"action_space", PythonJsonDumps(action_space)},
              {"env_spec", PythonJsonDumps(EnvSpecJson(info))},
              {"algorithm_name", info.algorithm_name},
              {"author", info.author},
              {"dataset_size", std::round(dataset_size_mb * 10.0) / 10.0},
              {"written_by", kWriter},
              {"main_data_sha256", metadata.main_data_sha256}};
}

bool WrittenByCfgail(const Json& json) {
  return json.is_object() && json.value("written_by", Json()) == kWriter;
}

void CheckTaskDimensions(const DatasetInfo& info, const std::string& where) {
  const auto task = Tasks().find(info.env_name);
  if (task == Tasks().end()) return;
  if (info.obs_dim != task->second.obs_dim || info.goal_dim != kTaskGoalDim ||
      info.action_dim != kTaskActionDim) {
    throw Error(where + ": " + EnvSpecId(info.env_name) + " has obs " +
                std::to_string(task->second.obs_dim) + ", goal " + std::to_string(kTaskGoalDim) +
                ", action " + std::to_string(kTaskActionDim) +
                " dimensions, but the dataset's spaces give obs " + std::to_string(info.obs_dim) +
                ", goal " + std::to_string(info.goal_dim) + ", action " +
                std::to_string(info.action_dim));
  }
}

Metadata MetadataFromJson(const Json& json, const std::string& where) {
  Metadata metadata;
  DatasetInfo& info = metadata.info;
  // totals and format
  metadata.total_episodes = JsonGet<int64_t>(json, "total_episodes", where);
  metadata.total_steps = JsonGet<int64_t>(json, "total_steps", where);
  const std::string format = JsonGet<std::string>(json, "data_format", where);
  if (format != "hdf5") throw Error(where + ": data_format expected 'hdf5', got '" + format + "'");
  info.dataset_id = JsonGet<std::string>(json, "dataset_id", where);
  info.algorithm_name = json.value("algorithm_name", "");
  info.author = AuthorFromJson(json, where);
  metadata.written_by_cfgail = WrittenByCfgail(json);
  metadata.main_data_sha256 = Sha256FromJson(json, where);

  // dimensions from the spaces
  const Json observation_space = ParseEncoded(json, "observation_space", where);
  const Json subspaces = observation_space.value("subspaces", Json());
  if (observation_space.value("type", "") != "Dict" || !subspaces.is_object()) {
    throw Error(where + ": observation_space expected a Dict space");
  }
  int dims[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    const std::string what = where + ": observation_space['" + kObservationKeys[i] + "']";
    if (!subspaces.contains(kObservationKeys[i])) throw Error(what + ": missing");
    dims[i] = BoxDim(subspaces[kObservationKeys[i]], what);
  }
  if (dims[0] != dims[1]) {
    throw Error(where + ": observation_space achieved_goal and desired_goal differ in size");
  }
  info.goal_dim = dims[0];
  info.obs_dim = dims[2];
  info.action_dim = BoxDim(ParseEncoded(json, "action_space", where), where + ": action_space");

  // env from the env spec
  const Json env_spec = ParseEncoded(json, "env_spec", where);
  info.env_name = EnvNameFromSpecId(JsonGet<std::string>(env_spec, "id", where + ": env_spec"));
  info.max_episode_steps = JsonGet<int>(env_spec, "max_episode_steps", where + ": env_spec");
  if (metadata.total_episodes < 0 || metadata.total_steps < 0 || info.max_episode_steps <= 0) {
    throw Error(
        where +
        ": total_episodes and total_steps must be non-negative and max_episode_steps positive");
  }
  return metadata;
}

}  // namespace cfgail::data
