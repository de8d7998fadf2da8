#include "cfgail/viz/episode_video.h"

#include <chrono>
#include <cstdio>
#include <functional>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/core/progress.h"
#include "cfgail/viz/png.h"
#include "cfgail/viz/video_writer.h"

namespace cfgail::viz {
namespace fs = std::filesystem;
namespace {

// "%.3f" of a value
std::string Fixed(double value, const char* format = "%.3f") {
  char text[32];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// the caption of frame `t` of episode `index`: title, episode, step, goal distance, success, D
Caption FrameCaption(const std::string& title, int index, int count, int t, int steps,
                     const env::GoalObservation& obs, bool success, const std::vector<float>& d) {
  Caption c;
  c.labels = title + "\nepisode\nstep\ngoal distance\nsuccess";
  c.values = "\n" + std::to_string(index + 1) + "/" + std::to_string(count) + "\n" +
             std::to_string(t) + "/" + std::to_string(steps) + "\n" +
             Fixed(env::GoalDistance(obs.achieved_goal.data(), obs.desired_goal.data(),
                                     static_cast<int>(obs.desired_goal.size())),
                   "%.3f m") +
             "\n" + (success ? "yes" : "no");
  // D of the step taken from this frame (none after the last step)
  if (!d.empty()) {
    c.labels += "\nD(s, g, a)";
    c.values += "\n" + (t < static_cast<int>(d.size()) ? Fixed(d[t]) : std::string("-"));
  }
  return c;
}

// the name of frame `n` in a frames folder
std::string FrameName(int n) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%05d.png", n);
  return name;
}

// the frames folder: staged beside it, promoted in one rename when complete
class FramesFolder {
 public:
  explicit FramesFolder(fs::path target) : target_(std::move(target)) {
    staged_ = TempSibling(target_);
    fs::create_directories(staged_);
  }
  ~FramesFolder() {
    std::error_code ignored;
    if (!promoted_) fs::remove_all(staged_, ignored);
  }
  // errors name the frames at the folder the user gave
  void Write(int n, const Frame& frame) {
    try {
      WritePng(staged_ / FrameName(n), frame);
    } catch (...) {
      RethrowAt(staged_, target_);
    }
  }
  void Promote() {
    try {
      SyncPath(staged_);
      ReplaceWith(staged_, target_);
    } catch (...) {
      RethrowAt(staged_, target_);
    }
    promoted_ = true;
  }

 private:
  fs::path target_, staged_;
  bool promoted_ = false;
};

}  // namespace

void CheckVideoOptions(const VideoOptions& o) {
  if (o.video.empty() && o.frames.empty()) {
    throw Error("no output: expected a video path (--out / --video) or a frames folder (--frames)");
  }
  for (const auto& [what, value] : {std::pair{"width", o.width}, std::pair{"height", o.height}}) {
    if (value < 16 || value > 4096 || value % 2 != 0) {
      throw Error(std::string("--") + what + " " + std::to_string(value) +
                  ": expected an even number of pixels from 16 to 4096");
    }
  }
  if (!o.video.empty()) {
    const fs::path parent = o.video.has_parent_path() ? o.video.parent_path() : fs::path(".");
    if (o.video.extension() != ".mp4") {
      throw Error(o.video.string() + ": expected a video path ending in .mp4");
    }
    if (fs::is_directory(o.video)) throw Error(o.video.string() + ": is a folder, expected a file");
    if (fs::exists(o.video) && !o.force) {
      throw Error(o.video.string() + ": exists; not replaced (--force replaces it)");
    }
    if (fs::exists(parent) && !fs::is_directory(parent)) {
      throw Error(o.video.string() + ": " + parent.string() + " is not a folder");
    }
  }
  if (!o.frames.empty() && fs::exists(o.frames)) {
    if (!fs::is_directory(o.frames)) {
      throw Error(o.frames.string() + ": expected a folder for the frames, found a file");
    }
    if (!fs::is_empty(o.frames)) {
      throw Error(o.frames.string() + ": expected an empty or absent folder for the frames");
    }
    if (!o.force) {
      throw Error(o.frames.string() + ": exists; not replaced (--force replaces the empty folder)");
    }
  }
}

VideoSummary RenderEpisodes(env::FetchEnv& env, const std::vector<ShownEpisode>& episodes,
                            const VideoOptions& options) {
  CheckVideoOptions(options);
  if (episodes.empty()) throw Error("no episodes to render: expected at least one");
  const int action_dim = env.ActionDim();
  long total = 0;
  for (const ShownEpisode& e : episodes) {
    if (e.actions.size() % action_dim != 0) {
      throw Error("episode of seed " + std::to_string(e.seed) + ": " +
                  std::to_string(e.actions.size()) + " action values, expected a multiple of " +
                  std::to_string(action_dim));
    }
    total += static_cast<long>(e.actions.size() / action_dim) + 1;
  }
  Renderer renderer(env, options.width, options.height, options.camera);
  VideoSummary summary;
  summary.backend = renderer.Backend();
  const auto start = std::chrono::steady_clock::now();
  // every frame of every episode to the video and/or the frames folder
  auto render_all = [&](VideoWriter* video) {
    std::unique_ptr<FramesFolder> folder;
    if (!options.frames.empty()) folder = std::make_unique<FramesFolder>(options.frames);
    ProgressLine progress("frame", total);
    auto emit = [&](const Frame& frame) {
      if (video) video->Add(frame);
      if (folder) folder->Write(summary.frames, frame);
      progress.Update(++summary.frames);
    };
    for (size_t i = 0; i < episodes.size(); ++i) {
      const ShownEpisode& e = episodes[i];
      const int steps = static_cast<int>(e.actions.size() / action_dim);
      const int count = static_cast<int>(episodes.size());
      env::GoalObservation obs = env.Reset(e.seed);
      bool success = env::GoalReached(obs.achieved_goal.data(), obs.desired_goal.data(),
                                      env.GoalDim(), env.DistanceThreshold());
      emit(renderer.Render(FrameCaption(options.title, i, count, 0, steps, obs, success, e.d)));
      for (int t = 0; t < steps; ++t) {
        const std::vector<double> action(e.actions.begin() + t * action_dim,
                                         e.actions.begin() + (t + 1) * action_dim);
        env::StepResult r = env.Step(action);
        obs = std::move(r.obs);
        emit(renderer.Render(
            FrameCaption(options.title, i, count, t + 1, steps, obs, r.is_success, e.d)));
      }
    }
    if (video) video->Finish();
    if (folder) folder->Promote();
    progress.Finish();
  };
  if (options.video.empty()) {
    render_all(nullptr);
  } else {
    WriteFileAtomicWith(options.video, [&](const fs::path& temp) {
      VideoWriter video(temp, options.width, options.height, kVideoFps);
      render_all(&video);
    });
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

void RemoveRendered(const VideoOptions& options, const VideoSummary& summary) {
  std::error_code ignored;
  if (!options.video.empty()) fs::remove(options.video, ignored);
  if (options.frames.empty()) return;
  for (int n = 0; n < summary.frames; ++n) fs::remove(options.frames / FrameName(n), ignored);
  fs::remove(options.frames, ignored);  // only while empty: a file another wrote there stays
}

}  // namespace cfgail::viz
