// viz/episode_video: recorded episodes shown as a video. Each episode is replayed on a FetchEnv
// from env.Reset(seed) with its recorded actions (same seed and actions give the same rollout bit
// for bit), one frame after the reset and one after each step, captioned with the goal distance,
// success and D's reward of the step where there is a D; the frames go into an H.264 MP4 and/or a
// folder of PNGs. Every output is written completely or not at all.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cfgail/env/fetch_env.h"
#include "cfgail/viz/renderer.h"

namespace cfgail::viz {

// One episode to show: replayed from Reset(seed) with its actions.
struct ShownEpisode {
  uint64_t seed = 0;
  std::vector<double> actions;  // [T * action_dim]
  std::vector<float> d;         // [T] D(s_t, g, a_t), or empty where the method has no D
};

struct VideoOptions {
  std::filesystem::path video;   // the MP4 to write, or empty
  std::filesystem::path frames;  // the folder of PNGs to write (frame_<n>.png), or empty
  int width = 480, height = 480;
  std::string camera = kDefaultCamera;
  std::string title;   // the caption's first line, e.g. "FetchPush  cf-goalgail  epoch 50"
  bool force = false;  // replace an existing video, or an existing (empty) frames folder
};

struct VideoSummary {
  int frames = 0;
  double seconds = 0.0;  // rendering, captioning and writing, GL set-up excluded
  std::string backend;   // the GL vendor and platform
  double FramesPerSecond() const { return seconds > 0 ? frames / seconds : 0.0; }
};

// The frame rate of the videos: one frame per env step of 0.04 s, as Gymnasium-Robotics renders.
inline constexpr int kVideoFps = 25;

// Checks `options` before any work: an output named, an even frame size of 16..4096, the video a
// .mp4 path that is not a folder and whose parent is a folder (or absent), the frames folder
// absent or empty, and neither there already unless `force`. Throws Error naming the option and
// what was expected.
void CheckVideoOptions(const VideoOptions& options);

// Replays and renders `episodes` (at least one) on `env` into options.video and/or
// options.frames, with a progress line on stderr. Throws Error (for no episodes, a bad option, an
// action count that is not a multiple of the action size, a GL or encoder failure) leaving no
// output behind.
VideoSummary RenderEpisodes(env::FetchEnv& env, const std::vector<ShownEpisode>& episodes,
                            const VideoOptions& options);

// Removes what RenderEpisodes wrote for `options` (summary.frames frames): the video, and the
// frames folder's PNGs, then the folder once empty (a command whose next output fails takes its
// video back, so that a rerun is not refused).
void RemoveRendered(const VideoOptions& options, const VideoSummary& summary);

}  // namespace cfgail::viz
