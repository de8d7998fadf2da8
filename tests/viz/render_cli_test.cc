// `cfgail render` on a tiny checkpoint and `cfgail demos --video`: the MP4 decodes (FFmpeg's
// libraries) to one frame per observation of each 50-step episode at the asked size, the summary
// line gives frames/s; bad input (no checkpoint, an unwritable output, zero episodes) is one clear
// error with no file left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cfgail/core/files.h"
#include "cfgail/viz/video_writer.h"
#include "tests/apps/run_cli.h"

namespace cfgail {
namespace {
namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cfgail_render_cli_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// a one-epoch goalgail run on FetchReach, made once per test process (ctest runs each test in
// its own, maybe side by side)
const fs::path& TinyRun() {
  static const fs::path run = [] {
    const fs::path dir = Fresh("run_" + std::to_string(getpid())) / "run";
    const Result r =
        RunCli("train --env FetchReach --method goalgail --epochs 1 --seed 3 --quiet --run " +
               dir.string() +
               " --set cycles=2 --set updates_per_cycle=2 --set batch_size=16 --set test_episodes=2"
               " --set num_demos=2 --set reward_samples=8");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return dir;
  }();
  return run;
}

// the entries of a folder
int Entries(const fs::path& dir) {
  int n = 0;
  for (auto it = fs::directory_iterator(dir); it != fs::directory_iterator(); ++it) ++n;
  return n;
}

TEST(RenderCliTest, TwoEpisodesOfATinyCheckpoint) {
  const fs::path out = Fresh("two") / "two.mp4";
  const Result r = RunCli("render " + TinyRun().string() +
                          " --episodes 2 --width 64 --height 48 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("102 frames of 64x48"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frames/s"), std::string::npos) << r.output;
  const viz::VideoInfo info = viz::ReadVideoInfo(out);
  EXPECT_EQ(info.frames, 2 * 51);
  EXPECT_EQ(info.width, 64);
  EXPECT_EQ(info.height, 48);
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(Entries(out.parent_path()), 1);
}

TEST(RenderCliTest, ForceReplacesAnExistingVideo) {
  const fs::path out = Fresh("force") / "v.mp4";
  std::ofstream(out) << "old";
  const Result r = RunCli("render " + TinyRun().string() +
                          " --episodes 1 --width 32 --height 32 --force --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(viz::ReadVideoInfo(out).frames, 51);
}

TEST(RenderCliTest, DemosVideoShowsTheRecordedEpisodes) {
  const fs::path dir = Fresh("demos");
  const Result r = RunCli("demos --env FetchReach --episodes 2 --out " + (dir / "data").string() +
                          " --video " + (dir / "demos.mp4").string() + " --width 32 --height 32");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("success 2/2, 102 frames of 32x32"), std::string::npos) << r.output;
  EXPECT_EQ(viz::ReadVideoInfo(dir / "demos.mp4").frames, 102);
}

TEST(RenderCliTest, BadInputIsOneClearErrorAndNoFile) {
  const fs::path dir = Fresh("bad");
  std::ofstream(dir / "file") << "keep";
  std::ofstream(dir / "old.mp4") << "mine";
  fs::create_directories(dir / "frames");
  fs::create_directories(dir / "not_a_run");
  // a run without its checkpoint
  fs::create_directories(dir / "no_checkpoint");
  fs::copy_file(TinyRun() / "config.json", dir / "no_checkpoint" / "config.json");
  fs::copy(TinyRun() / "demos", dir / "no_checkpoint" / "demos", fs::copy_options::recursive);
  const std::string out = " --out " + (dir / "out.mp4").string();
  struct Row {
    std::string args, mention;
  };
  for (const Row& row : std::vector<Row>{
           {"render " + (dir / "not_a_run").string() + out, "not_a_run: not a cfgail run"},
           {"render " + (dir / "no_checkpoint").string() + out, "checkpoint"},
           {"render " + TinyRun().string() + " --episodes 0" + out,
            "--episodes must be a positive integer, got 0"},
           {"render " + TinyRun().string() + " --out " + (dir / "file" / "x.mp4").string(),
            "file is not a folder"},
           {"render " + TinyRun().string() + " --width 33" + out, "--width 33: expected an even"},
           {"demos --env FetchReach --episodes 1 --out " + (dir / "d").string() + " --video " +
                (dir / "v.avi").string(),
            "expected a video path ending in .mp4"},
           // outputs of the user's, or where the next checkpoint would delete them
           {"render " + TinyRun().string() + " --out " + (dir / "old.mp4").string(),
            "old.mp4: exists; not replaced (--force replaces it)"},
           {"render " + TinyRun().string() + " --frames " + (dir / "frames").string(),
            "frames: exists; not replaced (--force replaces the empty folder)"},
           {"demos --env FetchReach --episodes 1 --out " + (dir / "d").string() + " --video " +
                (dir / "old.mp4").string(),
            "old.mp4: exists; not replaced"},
           {"render " + TinyRun().string() + " --out " +
                (TinyRun() / "checkpoint" / "v.mp4").string(),
            "inside the run's checkpoint/, which each checkpoint replaces"},
       }) {
    const Result r = RunCli(row.args);
    EXPECT_EQ(r.exit_code, 1) << row.args << "\n" << r.output;
    EXPECT_NE(r.output.find(row.mention), std::string::npos) << row.args << "\n" << r.output;
    EXPECT_NE(r.output.find("cfgail: error: "), std::string::npos) << r.output;
  }
  // no video and no dataset anywhere, the five entries as they were
  EXPECT_EQ(Entries(dir), 5);
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename() != "old.mp4") {
      EXPECT_NE(entry.path().extension(), ".mp4") << entry.path();
    }
  }
  EXPECT_EQ(ReadFile(dir / "old.mp4"), "mine");
  EXPECT_TRUE(fs::is_empty(dir / "frames"));
  EXPECT_FALSE(fs::exists(TinyRun() / "checkpoint" / "v.mp4"));
  EXPECT_FALSE(fs::exists(dir / "d"));
  EXPECT_FALSE(fs::exists(TinyRun() / "render.mp4"));
  EXPECT_EQ(fs::file_size(dir / "file"), 4u);
}

}  // namespace
}  // namespace cfgail
