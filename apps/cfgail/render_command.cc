// `cfgail render` plays a run's checkpointed policy (deterministic actions, as in test episodes)
// and writes the episodes as an MP4 and/or PNG frames, captioned with the goal distance, success
// and D's reward; ShownEpisodes turns recorded episodes into what viz/ replays (also for
// `cfgail demos --video`).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/env/fetch_env.h"
#include "cfgail/eval/saved_policy.h"
#include "cfgail/train/rollout.h"
#include "cfgail/viz/episode_video.h"
#include "commands.h"

namespace cfgail::app {

std::vector<viz::ShownEpisode> ShownEpisodes(const std::vector<data::Episode>& episodes,
                                             const std::vector<std::vector<float>>& d) {
  std::vector<viz::ShownEpisode> shown;
  for (size_t i = 0; i < episodes.size(); ++i) {
    shown.push_back(
        {episodes[i].seed, episodes[i].actions, i < d.size() ? d[i] : std::vector<float>{}});
  }
  return shown;
}

void PrintVideoSummary(const viz::VideoOptions& options, const viz::VideoSummary& summary,
                       const std::vector<data::Episode>& episodes) {
  int successes = 0;
  for (const data::Episode& e : episodes) successes += e.FinalSuccess();
  for (const auto& path : {options.video, options.frames}) {
    if (!path.empty()) std::printf("wrote %s\n", path.c_str());
  }
  std::printf(
      "%zu episodes, success %d/%zu, %d frames of %dx%d in %.2f s: %.1f frames/s "
      "(replay, render, caption, encode; %s)\n",
      episodes.size(), successes, episodes.size(), summary.frames, options.width, options.height,
      summary.seconds, summary.FramesPerSecond(), summary.backend.c_str());
}

void AddVideoOptions(CLI::App& cmd, viz::VideoOptions& options) {
  cmd.add_option("--frames", options.frames,
                 "Also (or only) write every frame as frame_<n>.png into this folder (absent or "
                 "empty)");
  cmd.add_option("--width", options.width, "Frame width in pixels (even, 16..4096)")
      ->capture_default_str();
  cmd.add_option("--height", options.height, "Frame height in pixels (even, 16..4096)")
      ->capture_default_str();
  cmd.add_option("--camera", options.camera,
                 "View: 'default' (Gymnasium-Robotics' Fetch view) or a camera of the model "
                 "(head_camera_rgb, gripper_camera_rgb)")
      ->capture_default_str();
}

// outputs inside the run's checkpoint/ would go with its next replacement: refused
void RequireOutsideCheckpoint(const std::filesystem::path& run_dir,
                              const std::vector<std::filesystem::path>& outputs) {
  const std::filesystem::path checkpoint =
      std::filesystem::weakly_canonical(run_dir / "checkpoint");
  for (const std::filesystem::path& out : outputs) {
    if (out.empty()) continue;
    const std::filesystem::path full = std::filesystem::weakly_canonical(out);
    const auto [end, _] =
        std::mismatch(checkpoint.begin(), checkpoint.end(), full.begin(), full.end());
    if (end == checkpoint.end()) {
      throw Error(out.string() +
                  ": inside the run's checkpoint/, which each checkpoint "
                  "replaces: expected a path outside it");
    }
  }
}

void AddRenderCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "render",
      "Play a run's checkpointed policy (deterministic actions, as in test episodes) and write an\n"
      "H.264 MP4 and/or PNG frames, captioned with goal distance, success and D's reward");
  auto dir = std::make_shared<std::string>();
  auto episodes = std::make_shared<int>(2);
  auto seed = std::make_shared<uint64_t>(1000003);
  auto options = std::make_shared<viz::VideoOptions>();
  cmd->add_option("dir", *dir, "Run directory (holding config.json and checkpoint/)")->required();
  cmd->add_option("--episodes", *episodes, "Episodes to play (> 0)")->capture_default_str();
  cmd->add_option("--seed", *seed, "Seed of the episodes (eval's default: the same episodes)")
      ->check(SeedRange())
      ->capture_default_str();
  cmd->add_option("--out", options->video, "MP4 to write (default DIR/render.mp4 unless --frames)");
  cmd->add_flag("--force", options->force,
                "Replace an existing MP4, or an existing empty --frames folder");
  AddVideoOptions(*cmd, *options);
  cmd->callback([=] {
    // every argument checked before the checkpoint is loaded
    if (*episodes <= 0) {
      throw Error("--episodes must be a positive integer, got " + std::to_string(*episodes));
    }
    if (options->video.empty() && options->frames.empty()) {
      options->video = std::filesystem::path(*dir) / "render.mp4";
    }
    viz::CheckVideoOptions(*options);
    RequireOutsideCheckpoint(*dir, {options->video, options->frames});
    // the policy's test episodes and D along them (policy and D alone, no replay buffers)
    std::unique_ptr<eval::SavedPolicy> run = eval::SavedPolicy::Load(*dir);
    const train::TrainConfig& config = run->Config();
    const std::vector<data::Episode> tests = run->TestEpisodes(*episodes, *seed);
    std::vector<std::vector<float>> d;
    for (const data::Episode& e : tests) d.push_back(run->EpisodeRewards(e));
    // replayed on a fresh env of the task, rendered
    env::FetchEnv env(env::FetchTaskByName(config.env));
    options->title = config.env + "  " + train::MethodName(config.method) + "  epoch " +
                     std::to_string(run->Epoch());
    const viz::VideoSummary summary = viz::RenderEpisodes(env, ShownEpisodes(tests, d), *options);
    PrintVideoSummary(*options, summary, tests);
  });
}

}  // namespace cfgail::app
