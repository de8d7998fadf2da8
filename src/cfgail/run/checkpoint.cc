#include "cfgail/run/checkpoint.h"

#include <torch/torch.h>

#include <cstdio>
#include <string>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/core/file_format.h"
#include "cfgail/core/files.h"
#include "cfgail/core/json.h"
#include "cfgail/core/sha256.h"

namespace cfgail::run {
using train::Agent;
using train::Metrics;
using train::RunState;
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

// the SHA-256 of every file of a staged checkpoint, by its path in it (rank-<r>/... for the other
// ranks' parts), but the checkpoint's own state.json
Json FileHashes(const fs::path& dir) {
  Json hashes = Json::object();
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().lexically_relative(dir).generic_string();
    if (e.is_regular_file() && name != "state.json") hashes[name] = Sha256HexOfFile(e.path());
  }
  return hashes;
}

// state.json 0 -> 1: "scm_pretrained" (true: every checkpoint before it was written after the
// pretraining) and "run_id" ("" for runs from before ids) always named
void NameScmAndRunId(Json& state) {
  if (!state.contains("scm_pretrained")) state["scm_pretrained"] = true;
  if (!state.contains("run_id")) state["run_id"] = "";
}

// state.json's format, of rank 0's and of every other rank's part
const FileFormat& StateFileFormat() {
  static const FileFormat format{"state.json", {&NameScmAndRunId}};
  return format;
}

// a part's state.json at the current format
Json ReadState(const fs::path& path) {
  return Migrate(ReadJsonFile(path), StateFileFormat(), path.string());
}

// the checkpoint's state.json names the run id of the run's run.json
void CheckRunId(const Json& state, const std::string& run_id, const std::string& where) {
  const std::string written_for = JsonGet<std::string>(state, "run_id", where);
  if (written_for != run_id) {
    throw Error(where + ": the checkpoint of another run (run id '" + written_for +
                "', this run's run.json says '" + run_id + "')");
  }
}

// the folder of rank r > 0's part inside a checkpoint
std::string PartName(int rank) { return "rank-" + std::to_string(rank); }

// the part of a checkpoint folder that rank `rank` writes and reads: the folder itself for rank 0,
// its rank-<r>/ for the others
fs::path PartOf(const fs::path& checkpoint, int rank) {
  return rank == 0 ? checkpoint : checkpoint / PartName(rank);
}

// every file of rank `rank`'s part that state.json names has its hash (without `buffers`, all
// but the replay buffers); a state.json naming none is damaged, not unchecked
void CheckFileHashes(const Json& state, const fs::path& dir, int rank, const std::string& where,
                     bool buffers = true) {
  if (!state.contains("files") || !state["files"].is_object() || state["files"].empty()) {
    throw Error(where +
                ": names no file hashes ('files'): expected the SHA-256 of every "
                "checkpoint file");
  }
  const Json files = JsonGet<Json>(state, "files", where);
  const std::string prefix = rank == 0 ? "" : PartName(rank) + "/";
  for (const auto& [name, hash] : files.items()) {
    const bool in_part =
        rank == 0 ? name.find('/') == std::string::npos : name.rfind(prefix, 0) == 0;
    const bool buffer = name == "buffer.bin" || name == "expert_buffer.bin";
    if (!in_part || (buffer && !buffers)) continue;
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
    const bool numbers = r.is_object() && std::all_of(r.begin(), r.end(),
                                                      [](const Json& v) { return v.is_number(); });
    if (!numbers || !r.contains("test/success_rate")) {
      throw Error(where + ": progress row " + std::to_string(rows.size() + 1) +
                  " must be an object of numbers with 'test/success_rate'");
    }
    rows.push_back(r.get<Metrics>());
  }
  return rows;
}

// this rank's counters and RNG states
Json RankState(const RunState& run) {
  return {{"epoch", run.epoch},
          {"episodes", run.episodes},
          {"env_steps", run.env_steps},
          {"wall_s", run.wall_s},
          {"scm_pretrained", run.scm_pretrained},
          {"explore_rng", run.explore_rng.State()},
          {"cf_rng", run.cf_rng.State()},
          {"norm_rng", run.norm_rng.State()},
          {"log_rng", run.log_rng.State()},
          {"torch_rng", ToHex(at::detail::getDefaultCPUGenerator().get_state())}};
}

void SetRankState(RunState& run, const Json& state, const std::string& where) {
  run.epoch = JsonGet<int>(state, "epoch", where);
  run.episodes = JsonGet<long>(state, "episodes", where);
  run.env_steps = JsonGet<long>(state, "env_steps", where);
  run.wall_s = JsonGet<double>(state, "wall_s", where);
  if (run.episodes < 0 || run.env_steps < 0 || run.wall_s < 0) {
    throw Error(where + ": 'episodes', 'env_steps' and 'wall_s' must not be negative");
  }
  run.scm_pretrained = JsonGet<bool>(state, "scm_pretrained", where);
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
}

// this rank's part of a staged checkpoint: the agent's files, its buffers and (other ranks) its
// state.json
void WritePart(const RunState& run, const fs::path& part) {
  fs::create_directories(part);
  run.agent->Save(part);
  run.buffer->Save((part / "buffer.bin").string());
  if (run.expert_buffer) run.expert_buffer->Save((part / "expert_buffer.bin").string());
  if (run.rank > 0)
    WriteJsonFile(part / "state.json", Versioned(RankState(run), StateFileFormat()));
}

// the checkpoint's state.json, last: rank 0's counters and RNG states, the progress rows, the
// number of ranks (where more than one) and the hash of every other file of every part
void WriteState(const RunState& run, const fs::path& stage) {
  Json state = RankState(run);
  Json rows = Json::array();
  for (const Metrics& r : run.rows) rows.push_back(r);
  state["rows"] = rows;
  if (SizeOf(run.world) > 1) state["ranks"] = SizeOf(run.world);
  state["run_id"] = run.run_id;
  state["files"] = FileHashes(stage);
  WriteJsonFile(stage / "state.json", Versioned(state, StateFileFormat()));
}

// several ranks: each writes its part and reports it to rank 0 with the digest of its learnable
// state; rank 0 promotes the staged checkpoint only when every part is written and every digest
// is its own, and tells every rank the outcome
void SaveCheckpointOfRanks(const RunState& run, const fs::path& target, const fs::path& stage) {
  Collective& world = *run.world;
  Json report = {{"digest", run.agent->StateDigest()}, {"error", ""}};
  try {
    WritePart(run, PartOf(stage, run.rank));
  } catch (const std::exception& e) {
    report["error"] = e.what();
  }
  const std::vector<std::string> reports = world.Gather(report.dump());
  std::string outcome;
  if (run.rank == 0) {
    try {
      for (size_t r = 0; r < reports.size(); ++r) {
        const Json got = Json::parse(reports[r]);
        if (!got["error"].get<std::string>().empty()) {
          throw Error("rank " + std::to_string(r) + ": " + got["error"].get<std::string>());
        }
        if (got["digest"] != report["digest"]) {
          throw Error(target.string() + ": at epoch " + std::to_string(run.epoch) + " rank " +
                      std::to_string(r) +
                      "'s networks or normalisers differ from rank 0's "
                      "(the ranks diverged)");
        }
      }
      WriteState(run, stage);
      ReplaceWith(stage, target);
    } catch (const std::exception& e) {
      outcome = NamedAt(e.what(), stage, target);
      std::error_code ignored;
      fs::remove_all(stage, ignored);
    }
  }
  world.Broadcast(outcome);
  if (!outcome.empty()) throw Error(outcome);
}

}  // namespace

void SaveCheckpoint(const RunState& run, const fs::path& run_dir) {
  const fs::path target = run_dir / "checkpoint";
  // rank 0 names the staging folder; every rank writes its part into it
  std::string stage = run.rank == 0 ? TempSibling(target).string() : "";
  if (SizeOf(run.world) > 1) {
    run.world->Broadcast(stage);
    SaveCheckpointOfRanks(run, target, stage);
    return;
  }
  try {
    // every part into the staging folder, then state.json naming their hashes, then one swap
    WritePart(run, stage);
    WriteState(run, stage);
    ReplaceWith(stage, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(stage, ignored);
    RethrowAt(stage, target);
  }
}

void LoadCheckpoint(RunState& run, const fs::path& run_dir, int ranks) {
  const fs::path dir = run_dir / "checkpoint";
  const std::string where = (dir / "state.json").string();
  const Json state = ReadState(dir / "state.json");
  const int written = state.contains("ranks") ? JsonGet<int>(state, "ranks", where) : 1;
  if (written != ranks) {
    throw Error(where + ": a checkpoint of " + std::to_string(written) + " ranks, expected " +
                std::to_string(ranks) + " (config.json \"ranks\")");
  }
  // rank 0: the checkpoint is this run's (runs from before run ids carry none on either side)
  if (run.rank == 0) CheckRunId(state, run.run_id, where);
  // this rank's part: its files checked against the hashes, its counters and RNG states
  const fs::path part = PartOf(dir, run.rank);
  CheckFileHashes(state, dir, run.rank, where);
  run.agent->Load(part);
  run.buffer->Load((part / "buffer.bin").string());
  if (run.expert_buffer) run.expert_buffer->Load((part / "expert_buffer.bin").string());
  if (run.rank == 0) {
    SetRankState(run, state, where);
  } else {
    SetRankState(run, ReadState(part / "state.json"), (part / "state.json").string());
  }
  run.rows = ReadRows(state, where);
  if (run.epoch < 0 || run.epoch > run.config.epochs ||
      static_cast<int>(run.rows.size()) != run.epoch) {
    throw Error(where + ": epoch " + std::to_string(run.epoch) + " does not match " +
                std::to_string(run.rows.size()) + " progress rows and " +
                std::to_string(run.config.epochs) + " configured epochs");
  }
}

int LoadAgent(Agent& agent, const fs::path& run_dir, const std::string& run_id) {
  const fs::path dir = run_dir / "checkpoint";
  const std::string where = (dir / "state.json").string();
  const Json state = ReadState(dir / "state.json");
  CheckRunId(state, run_id, where);
  CheckFileHashes(state, dir, 0, where, /*buffers=*/false);
  agent.Load(dir);
  return JsonGet<int>(state, "epoch", where);
}

}  // namespace cfgail::run
