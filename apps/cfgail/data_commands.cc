// `cfgail demos` records expert demonstrations into a Minari-layout dataset (and with --video
// renders them); `cfgail inspect` validates one and prints its summary.
#include <cstdio>
#include <iostream>

#include "cfgail/core/error.h"
#include "cfgail/core/progress.h"
#include "cfgail/data/minari_dataset.h"
#include "cfgail/env/fetch_env.h"
#include "cfgail/env/goal_env.h"
#include "cfgail/train/rollout.h"
#include "commands.h"

namespace cfgail::app {
namespace {

void PrintSummary(const data::DatasetSummary& s, bool json) {
  if (json) {
    std::cout << data::SummaryToJson(s).dump() << std::endl;
    return;
  }
  std::printf("env           %s\nepisodes      %d\nsteps         %ld\n", s.env.c_str(), s.episodes,
              s.steps);
  std::printf("dims          obs %d, goal %d, action %d\n", s.obs_dim, s.goal_dim, s.action_dim);
  std::printf("success rate  %.3f (final step)\nmean return   %.2f\n", s.success_rate,
              s.mean_return);
}

// the options of `cfgail demos`
struct DemosArgs {
  std::string env = "FetchPush";
  int episodes = 10;
  uint64_t seed = 0;
  std::string out;
  bool json = false, force = false;
  viz::VideoOptions video;
};

// records the demos, renders them first when asked (a video that fails leaves no dataset behind,
// a dataset that fails takes the video back), writes the dataset and prints its summary
void RecordDemosCommand(DemosArgs& a) {
  if (a.episodes <= 0) {
    throw Error("--episodes must be a positive integer, got " + std::to_string(a.episodes));
  }
  a.video.force = a.force;
  const bool render = !a.video.video.empty() || !a.video.frames.empty();
  if (render) viz::CheckVideoOptions(a.video);
  const auto overwrite = a.force ? data::Overwrite::kOwnDataset : data::Overwrite::kNever;
  data::CheckDatasetTarget(a.out, overwrite);
  auto env = env::MakeEnv(a.env);
  // record with a progress line, one episode at a time
  ProgressLine progress("episode", a.episodes);
  int successes = 0;
  const train::Demos demos =
      train::RecordDemos(*env, a.episodes, a.seed, [&](int done, const data::Episode& e) {
        successes += e.FinalSuccess();
        progress.Update(done, "success " + std::to_string(successes) + "/" + std::to_string(done));
      });
  progress.Finish();
  viz::VideoSummary shown;
  if (render) {
    env::FetchEnv fetch(env::FetchTaskByName(a.env));
    a.video.title = a.env + "  expert demos";
    shown = viz::RenderEpisodes(fetch, ShownEpisodes(demos.episodes), a.video);
  }
  try {
    data::WriteDataset(a.out, demos.info, demos.episodes, overwrite);
  } catch (...) {
    if (render) viz::RemoveRendered(a.video, shown);
    throw;
  }
  const data::DatasetSummary summary = data::Summarise(data::ReadDataset(a.out, a.env));
  if (!a.json) std::printf("wrote %s\n", a.out.c_str());
  PrintSummary(summary, a.json);
  // no video summary with --json
  if (render && !a.json) PrintVideoSummary(a.video, shown, demos.episodes);
}

}  // namespace

void AddDemosCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("demos", "Record scripted-expert demonstrations (Minari HDF5)");
  auto args = std::make_shared<DemosArgs>();
  cmd->add_option("--env", args->env, "Task: FetchReach, FetchPush, FetchPickAndPlace, FetchSlide")
      ->capture_default_str();
  cmd->add_option("--episodes", args->episodes, "Number of episodes to record (> 0)")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed; episode i resets with a seed split from it")
      ->check(SeedRange())
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Dataset folder to write (<out>/data/main_data.hdf5)")
      ->required();
  cmd->add_flag("--json", args->json,
                "Print one JSON object (episodes, steps, success_rate) on stdout");
  cmd->add_flag("--force", args->force,
                "Replace an existing dataset that cfgail wrote at <out>/data (anything else "
                "there is never replaced), and an existing --video or empty --frames folder");
  cmd->add_option("--video", args->video.video,
                  "Also render the recorded episodes into this MP4 (as `cfgail render` does)");
  AddVideoOptions(*cmd, args->video);
  cmd->callback([args] { RecordDemosCommand(*args); });
}

void AddInspectCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("inspect", "Validate a Minari-layout dataset and summarise it");
  auto dir = std::make_shared<std::string>();
  auto env_name = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("dir", *dir, "Dataset folder (holding data/main_data.hdf5)")->required();
  cmd->add_option("--env", *env_name, "Fail unless the dataset belongs to this task");
  cmd->add_flag("--json", *json, "Print the summary as one JSON object");
  cmd->callback([=] { PrintSummary(data::Summarise(data::ReadDataset(*dir, *env_name)), *json); });
}

}  // namespace cfgail::app
