#include "cfgail/train/config.h"

#include "cfgail/core/error.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/train/presets.h"

namespace cfgail::train {
namespace {

const char* const kWhere = "train config";

void Require(bool ok, const std::string& key, const std::string& expected, const Json& value) {
  if (!ok)
    throw Error(std::string(kWhere) + ": '" + key + "' must be " + expected + ", got " +
                value.dump());
}

}  // namespace

}  // namespace cfgail::train

namespace cfgail {
const std::vector<std::string>& EnumNames<train::PolicyInput>::Get() {
  static const std::vector<std::string> names = {"state-goal-motivator", "motivator"};
  return names;
}
const std::vector<std::string>& EnumNames<train::TargetClip>::Get() {
  static const std::vector<std::string> names = {"reward-range", "nonpositive"};
  return names;
}
const std::vector<std::string>& EnumNames<train::CycleOrder>::Get() {
  static const std::vector<std::string> names = {"d-then-policy", "policy-then-d"};
  return names;
}
}  // namespace cfgail

namespace cfgail::train {

const std::vector<std::string>& MethodNames() {
  static const std::vector<std::string> names = {"her", "goalgail", "cf-goalgail"};
  return names;
}

Method ParseMethod(const std::string& name) { return ParseEnum<Method>(name, "unknown method"); }

std::string MethodName(Method method) { return EnumName(method); }

void TrainConfig::Validate() const {
  env::EnvIndex(env);  // throws for an unknown env name
  // the demos to record (a --demos dataset's count is the episodes it holds)
  Require(!demos.empty() || (num_demos >= 1 && num_demos <= 100000), "num_demos",
          "an integer in [1, 100000] to record", num_demos);
  CheckFieldRanges(*this, kWhere);
  if (!preset.empty()) CheckPreset(preset, method);
  for (int e : trajectory_epochs) {
    Require(e <= epochs, "trajectory_epochs", "epochs in [1, epochs]", e);
  }
  ddpg.Validate();
  discriminator.Validate();
  scm.Validate();
}

namespace {

// config.json 0 -> 1: the counterfactual keys move from the top level into scm
void MoveCounterfactualKeysIntoScm(Json& j) {
  for (const char* key : {"cf_sigma", "cf_per_sample", "cf_source"}) {
    if (!j.contains(key)) continue;
    if (j.contains("scm") && j["scm"].is_object() && j["scm"].contains(key)) {
      throw Error(std::string(kWhere) + ": '" + key + "' and 'scm." + key +
                  "' both given (they are one key; use scm." + key + ")");
    }
    j["scm"][key] = j[key];
    j.erase(key);
  }
}

}  // namespace

const FileFormat& ConfigFileFormat() {
  static const FileFormat format{"config.json", {&MoveCounterfactualKeysIntoScm}};
  return format;
}

TrainConfig TrainConfig::FromJson(const Json& config) {
  if (!config.is_object()) throw Error(std::string(kWhere) + ": expected a JSON object");
  TrainConfig c;
  ConfigFromJson(Migrate(config, ConfigFileFormat(), kWhere), kWhere, c);
  return c;
}

Json TrainConfig::ToFileJson() const { return Versioned(ToJson(), ConfigFileFormat()); }

void ApplyOverride(Json& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw Error("--set '" + assignment + "': expected key=value, e.g. ddpg.gamma=0.95");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  // the shorthand for every network's bfloat16 products
  if (path == "bf16") {
    for (const char* key : {"ddpg.bf16_matmul", "discriminator.bf16_matmul", "scm.bf16_matmul"}) {
      ApplyOverride(config, std::string(key) + "=" + text);
    }
    return;
  }
  Json value;
  try {
    value = Json::parse(text);
  } catch (const nlohmann::json::exception&) {
    value = text;  // a bare word (or a number JSON cannot hold, e.g. 1e999) is a string
  }
  // a preset's keys at once (presets.h)
  if (path == "preset") {
    if (!value.is_string()) throw Error("--set '" + assignment + "': expected a preset name");
    ApplyPreset(config, value.get<std::string>());
    return;
  }
  // walk "a.b.c", creating objects on the way
  Json* node = &config;
  size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string key = path.substr(start, dot - start);
    if (key.empty()) throw Error("--set '" + assignment + "': empty key in '" + path + "'");
    if (!node->is_null() && !node->is_object()) {
      throw Error("--set '" + assignment + "': '" + path.substr(0, start - 1) +
                  "' is not a group of keys");
    }
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    node = &(*node)[key];
    start = dot + 1;
  }
}

}  // namespace cfgail::train
