#include "cfgail/train/checkpoint.h"

#include <torch/torch.h>

#include <cstdio>
#include <string>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/core/json.h"
#include "cfgail/core/sha256.h"

namespace cfgail::train {
namespace fs = std::filesystem;
namespace {

// hex text of a tensor's bytes (the torch generator state) and back
std::string ToHex(const torch::Tensor& bytes) {
  const torch::Tensor c = bytes.contiguous();
  const auto* p = c.data_ptr<uint8_t>();
  std::string out;
  char buf[3];
  for (int64_t i = 0; i < c.numel(); ++i) std::snprintf(buf, sizeof(buf), "%02x", p[i]), out += buf;
  return out;
}

torch::Tensor FromHex(const std::string& hex, const std::string& where) {
  if (hex.size() % 2 != 0 || hex.find_first_not_of("0123456789abcdef") != std::string::npos) {
    throw Error(where + ": 'torch_rng' must be an even number of lowercase hex digits");
  }
  torch::Tensor t = torch::empty({static_cast<int64_t>(hex.size() / 2)}, torch::kUInt8);
  auto* p = t.data_ptr<uint8_t>();
  for (size_t i = 0; i < hex.size(); i += 2) p[i / 2] = std::stoi(hex.substr(i, 2), nullptr, 16);
  return t;
}

// the SHA-256 of every file of a staged checkpoint but state.json
Json FileHashes(const fs::path& dir) {
  Json hashes = Json::object();
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().filename() != "state.json") {
      hashes[e.path().filename().string()] = Sha256HexOfFile(e.path());
    }
  }
  return hashes;
}

// every file state.json names has its hash (checkpoints from before hashes name none)
void CheckFileHashes(const Json& state, const fs::path& dir, const std::string& where) {
  if (!state.contains("files")) return;
  const Json files = JsonGet<Json>(state, "files", where);
  for (const auto& [name, hash] : files.items()) {
    const fs::path file = dir / name;
    if (!hash.is_string() || Sha256HexOfFile(file) != hash.get<std::string>()) {
      throw Error(file.string() + ": damaged (its SHA-256 differs from the one in " + where + ")");
    }
  }
}

// the progress rows of state.json: one object of numbers per epoch, each with its test success
std::vector<Metrics> ReadRows(const Json& state, const std::string& where) {
  std::vector<Metrics> rows;
  const Json all = JsonGet<Json>(state, "rows", where);
  for (const Json& r : all) {
    const bool numbers = r.is_object() && std::all_of(r.begin(), r.end(), [](const Json& v) {
                           return v.is_number();
                         });
    if (!numbers || !r.contains("test/success_rate")) {
      throw Error(where + ": progress row " + std::to_string(rows.size() + 1) +
                  " must be an object of numbers with 'test/success_rate'");
    }
    rows.push_back(r.get<Metrics>());
  }
  return rows;
}

}  // namespace

void SaveCheckpoint(const RunState& run, const fs::path& run_dir) {
  const fs::path target = run_dir / "checkpoint";
  const fs::path stage = TempSibling(target);
  try {
    // every part into the staging folder, then state.json naming their hashes, then one swap
    fs::create_directories(stage);
    run.agent->Save(stage);
    run.buffer->Save((stage / "buffer.bin").string());
    if (run.expert_buffer) run.expert_buffer->Save((stage / "expert_buffer.bin").string());
    Json rows_json = Json::array();
    for (const Metrics& r : run.rows) rows_json.push_back(r);
    const Json state = {
        {"epoch", run.epoch}, {"episodes", run.episodes}, {"env_steps", run.env_steps},
        {"wall_s", run.wall_s}, {"scm_pretrained", run.scm_pretrained},
        {"explore_rng", run.explore_rng.State()}, {"cf_rng", run.cf_rng.State()},
        {"norm_rng", run.norm_rng.State()}, {"log_rng", run.log_rng.State()},
        {"torch_rng", ToHex(at::detail::getDefaultCPUGenerator().get_state())},
        {"rows", rows_json}, {"files", FileHashes(stage)}};
    WriteJsonFile(stage / "state.json", state);
    ReplaceWith(stage, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(stage, ignored);
    throw;
  }
}

void LoadCheckpoint(RunState& run, const fs::path& run_dir) {
  const fs::path dir = run_dir / "checkpoint";
  const std::string where = (dir / "state.json").string();
  const Json state = ReadJsonFile(dir / "state.json");
  CheckFileHashes(state, dir, where);
  run.agent->Load(dir);
  run.buffer->Load((dir / "buffer.bin").string());
  if (run.expert_buffer) run.expert_buffer->Load((dir / "expert_buffer.bin").string());
  run.epoch = JsonGet<int>(state, "epoch", where);
  run.episodes = JsonGet<long>(state, "episodes", where);
  run.env_steps = JsonGet<long>(state, "env_steps", where);
  run.wall_s = JsonGet<double>(state, "wall_s", where);
  // checkpoints from before this key were all written after the pretraining
  run.scm_pretrained = state.value("scm_pretrained", true);
  run.explore_rng.SetState(JsonGet<std::string>(state, "explore_rng", where));
  run.cf_rng.SetState(JsonGet<std::string>(state, "cf_rng", where));
  run.norm_rng.SetState(JsonGet<std::string>(state, "norm_rng", where));
  run.log_rng.SetState(JsonGet<std::string>(state, "log_rng", where));
  at::Generator generator = at::detail::getDefaultCPUGenerator();  // a handle to the global one
  try {
    generator.set_state(FromHex(JsonGet<std::string>(state, "torch_rng", where), where));
  } catch (const c10::Error& e) {
    throw Error(where + ": 'torch_rng' is not a torch generator state (" +
                e.what_without_backtrace() + ")");
  }
  run.rows = ReadRows(state, where);
  if (run.epoch < 0 || run.epoch > run.config.epochs ||
      static_cast<int>(run.rows.size()) != run.epoch) {
    throw Error(where + ": epoch " + std::to_string(run.epoch) + " does not match " +
                std::to_string(run.rows.size()) + " progress rows and " +
                std::to_string(run.config.epochs) + " configured epochs");
  }
}

}  // namespace cfgail::train
