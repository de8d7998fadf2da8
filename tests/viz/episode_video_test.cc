// Episodes into videos: the MP4 decodes with FFmpeg's libraries to one frame per observation at
// the asked size, the frames folder holds the same frames as PNGs, and bad input (no episodes, no
// output, an output path that cannot be written, a folder with files, a failure mid-render) is a
// clear error that leaves no file behind and nothing existing changed.
#include "cfgail/viz/episode_video.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "cfgail/core/error.h"
#include "cfgail/viz/video_writer.h"

namespace cfgail::viz {
namespace {
namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cfgail_viz_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// mean |a - b| over the bytes of two frames of one size
double MeanAbsDifference(const Frame& a, const Frame& b) {
  EXPECT_EQ(a.rgb.size(), b.rgb.size());
  double sum = 0.0;
  for (size_t i = 0; i < a.rgb.size() && i < b.rgb.size(); ++i)
    sum += std::abs(a.rgb[i] - b.rgb[i]);
  return sum / a.rgb.size();
}

// an episode of `steps` steps pushing towards +x, then -y
ShownEpisode Episode(uint64_t seed, int steps) {
  ShownEpisode e{seed, {}, {}};
  for (int t = 0; t < steps; ++t)
    e.actions.insert(e.actions.end(), {t < 3 ? 1.0 : 0.0, -0.5, 0.0, 0.0});
  return e;
}

// the error text of RenderEpisodes, "no error" when it succeeds
std::string RenderError(const std::vector<ShownEpisode>& episodes, const VideoOptions& options) {
  env::FetchEnv env(env::FetchTaskByName("FetchReach"));
  try {
    RenderEpisodes(env, episodes, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(EpisodeVideoTest, Mp4AndFramesHoldOneFramePerObservation) {
  const fs::path dir = Fresh("video");
  env::FetchEnv env(env::FetchTaskByName("FetchPush"));
  VideoOptions options;
  options.video = dir / "two.mp4";
  options.frames = dir / "frames";
  options.width = 128;
  options.height = 96;
  options.title = "test";
  ShownEpisode with_d = Episode(5, 4);
  with_d.d = {0.1f, 0.2f, 0.3f, 0.4f};
  const VideoSummary summary = RenderEpisodes(env, {with_d, Episode(6, 6)}, options);
  // (4 + 1) + (6 + 1) frames
  EXPECT_EQ(summary.frames, 12);
  EXPECT_GT(summary.FramesPerSecond(), 0.0);
  const VideoInfo info = ReadVideoInfo(options.video);
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.frames, 12);
  EXPECT_EQ(info.width, 128);
  EXPECT_EQ(info.height, 96);
  EXPECT_DOUBLE_EQ(info.fps, kVideoFps);
  int pngs = 0;
  for (const auto& entry : fs::directory_iterator(options.frames)) {
    ++pngs;
    EXPECT_EQ(ReadVideoInfo(entry.path()).width, 128) << entry.path();
  }
  EXPECT_EQ(pngs, 12);
  // the video's first frame is the first PNG but for H.264's small loss; the last PNG another
  const Frame first = ReadVideoInfo(options.frames / "frame_00000.png").first;
  const Frame last = ReadVideoInfo(options.frames / "frame_00011.png").first;
  EXPECT_LT(MeanAbsDifference(info.first, first), 3.0);
  EXPECT_GT(MeanAbsDifference(first, last), 0.1);
  // nothing else in the folder: no staging left
  int entries = 0;
  for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(entries, 2);
}

TEST(EpisodeVideoTest, BadInputIsAClearErrorAndLeavesNoFile) {
  const fs::path dir = Fresh("bad");
  VideoOptions video;
  video.video = dir / "out.mp4";
  video.width = 32;
  video.height = 32;
  EXPECT_NE(RenderError({}, video).find("no episodes to render"), std::string::npos);
  VideoOptions none = video;
  none.video.clear();
  EXPECT_NE(RenderError({Episode(0, 2)}, none).find("no output"), std::string::npos);
  VideoOptions avi = video;
  avi.video = dir / "out.avi";
  EXPECT_NE(RenderError({Episode(0, 2)}, avi).find("expected a video path ending in .mp4"),
            std::string::npos);
  // a folder that is a file
  std::ofstream(dir / "file") << "keep";
  VideoOptions under_file = video;
  under_file.video = dir / "file" / "out.mp4";
  EXPECT_NE(RenderError({Episode(0, 2)}, under_file).find("file is not a folder"),
            std::string::npos);
  // a frames folder with files in it is left alone
  fs::create_directories(dir / "frames");
  std::ofstream(dir / "frames" / "mine.txt") << "mine";
  VideoOptions full = video;
  full.frames = dir / "frames";
  EXPECT_NE(RenderError({Episode(0, 2)}, full).find("expected an empty or absent folder"),
            std::string::npos);
  // a NaN action fails in the middle of the video: no MP4, no frames folder, no staging
  ShownEpisode nan = Episode(0, 4);
  nan.actions[9] = std::numeric_limits<double>::quiet_NaN();
  VideoOptions both = video;
  both.frames = dir / "new_frames";
  const std::string mid = RenderError({Episode(1, 3), nan}, both);
  EXPECT_NE(mid.find("finite"), std::string::npos) << mid;
  // only what was there before
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"file", "frames"}));
  EXPECT_TRUE(fs::exists(dir / "frames" / "mine.txt"));
  EXPECT_EQ(fs::file_size(dir / "file"), 4u);
}

}  // namespace
}  // namespace cfgail::viz
