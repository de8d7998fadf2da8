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

}  // namespace

void AddDemosCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("demos", "Record scripted-expert demonstrations (Minari HDF5)");
  auto env_name = std::make_shared<std::string>("FetchPush");
  auto episodes = std::make_shared<int>(10);
  auto seed = std::make_shared<uint64_t>(0);
  auto out = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto force = std::make_shared<bool>(false);
  auto video = std::make_shared<viz::VideoOptions>();
  cmd->add_option("--env", *env_name, "Task: FetchReach, FetchPush, FetchPickAndPlace, FetchSlide")
      ->capture_default_str();
  cmd->add_option("--episodes", *episodes, "Number of episodes to record (> 0)")
      ->capture_default_str();
  cmd->add_option("--seed", *seed, "Seed; episode i resets with a seed split from it")
      ->check(SeedRange())
      ->capture_default_str();
  cmd->add_option("--out", *out, "Dataset folder to write (<out>/data/main_data.hdf5)")->required();
  cmd->add_flag("--json", *json, "Print one JSON object (episodes, steps, success_rate) on stdout");
  cmd->add_flag("--force", *force,
                "Replace an existing dataset that cfgail wrote at <out>/data (anything else "
                "there is never replaced), and an existing --video or empty --frames folder");
  cmd->add_option("--video", video->video,
                  "Also render the recorded episodes into this MP4 (as `cfgail render` does)");
  AddVideoOptions(*cmd, *video);
  cmd->callback([=] {
    if (*episodes <= 0) {
      throw Error("--episodes must be a positive integer, got " + std::to_string(*episodes));
    }
    video->force = *force;
    const bool render = !video->video.empty() || !video->frames.empty();
    if (render) viz::CheckVideoOptions(*video);
    const auto overwrite = *force ? data::Overwrite::kOwnDataset : data::Overwrite::kNever;
    data::CheckDatasetTarget(*out, overwrite);
    auto env = env::MakeEnv(*env_name);
    // record with a progress line, one episode at a time
    ProgressLine progress("episode", *episodes);
    int successes = 0;
    const train::Demos demos =
        train::RecordDemos(*env, *episodes, *seed, [&](int done, const data::Episode& e) {
          successes += e.FinalSuccess();
          progress.Update(done, "success " + std::to_string(successes) + "/" + std::to_string(done));
        });
    progress.Finish();
    // the recorded episodes replayed and rendered first: a video that fails (GL, the encoder, a
    // full disk) leaves no dataset behind, and a dataset that fails takes the video back
    viz::VideoSummary shown;
    if (render) {
      env::FetchEnv fetch(env::FetchTaskByName(*env_name));
      video->title = *env_name + "  expert demos";
      shown = viz::RenderEpisodes(fetch, ShownEpisodes(demos.episodes), *video);
    }
    try {
      data::WriteDataset(*out, demos.info, demos.episodes, overwrite);
    } catch (...) {
      if (render) viz::RemoveRendered(*video, shown);
      throw;
    }
    const data::DatasetSummary summary = data::Summarise(data::ReadDataset(*out, *env_name));
    if (!*json) std::printf("wrote %s\n", out->c_str());
    PrintSummary(summary, *json);
    // no video summary with --json
    if (render && !*json) PrintVideoSummary(*video, shown, demos.episodes);
  });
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
