// train: named presets, sets of config keys that `cfgail train --preset NAME` applies at once.
// A preset is written into config.json as its keys (the resolved config) and its name ("preset"),
// so a run's config says everything it trained with.
#pragma once

#include <string>
#include <vector>

#include "cfgail/core/json.h"
#include "cfgail/train/config.h"

namespace cfgail::train {

// One key of a preset: "key=value" as --set takes it, and where the value comes from.
struct PresetKey {
  std::string assignment;
  std::string source;
};

// The known preset names.
const std::vector<std::string>& PresetNames();
// The keys of preset `name`, in the order they are applied; Error naming the known ones otherwise.
const std::vector<PresetKey>& PresetKeys(const std::string& name);
// Sets every key of preset `name` in the config JSON object `config`, and "preset" to `name`.
void ApplyPreset(Json& config, const std::string& name);
// Error when `name` is no preset or does not apply to `method`.
void CheckPreset(const std::string& name, Method method);
// The presets for --help: each name, what it is for, and its keys with their sources.
std::string PresetHelp();

}  // namespace cfgail::train
