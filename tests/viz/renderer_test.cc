// The offscreen renderer: frames of a state are not blank, another state gives another frame, the
// goal is drawn where the env's goal is, and bad sizes or cameras are clear errors; PNG frames
// decode to the frame's size.
#include "cfgail/viz/renderer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "cfgail/core/error.h"
#include "cfgail/viz/png.h"
#include "cfgail/viz/video_writer.h"

namespace cfgail::viz {
namespace {

// the share of pixels whose colour differs between two frames of one size
double ChangedShare(const Frame& a, const Frame& b) {
  int changed = 0;
  for (size_t p = 0; p < a.rgb.size(); p += 3) {
    changed += a.rgb[p] != b.rgb[p] || a.rgb[p + 1] != b.rgb[p + 1] || a.rgb[p + 2] != b.rgb[p + 2];
  }
  return 3.0 * changed / a.rgb.size();
}

// pixels of the target's pure red (r high, g and b low)
int RedPixels(const Frame& f) {
  int red = 0;
  for (size_t p = 0; p < f.rgb.size(); p += 3)
    red += f.rgb[p] > 150 && f.rgb[p + 1] < 60 && f.rgb[p + 2] < 60;
  return red;
}

TEST(RendererTest, FramesShowTheStateNotABlankImage) {
  env::FetchEnv env(env::FetchTaskByName("FetchPush"));
  Renderer renderer(env, 96, 64);
  env.Reset(1);
  const Frame first = renderer.Render();
  ASSERT_EQ(first.width, 96);
  ASSERT_EQ(first.height, 64);
  ASSERT_EQ(first.rgb.size(), 96u * 64u * 3u);
  // many colours, not one fill
  std::set<int> colours;
  for (size_t p = 0; p < first.rgb.size(); p += 3) {
    colours.insert(first.rgb[p] << 16 | first.rgb[p + 1] << 8 | first.rgb[p + 2]);
  }
  EXPECT_GT(colours.size(), 50u);
  // the same state renders the same frame; a moved arm renders another
  EXPECT_EQ(renderer.Render().rgb, first.rgb);
  for (int t = 0; t < 10; ++t) env.Step({1.0, 1.0, 1.0, 0.0});
  EXPECT_GT(ChangedShare(first, renderer.Render()), 0.01);
}

TEST(RendererTest, TheGoalIsDrawnAtTheEnvsGoal) {
  env::FetchEnv env(env::FetchTaskByName("FetchReach"));
  Renderer renderer(env, 160, 160);
  env.Reset(3);
  const Frame seen = renderer.Render();
  EXPECT_GT(RedPixels(seen), 0);
  // a goal far out of view takes the red sphere with it
  env.SetGoal({-20.0, -20.0, -20.0});
  const Frame moved = renderer.Render();
  EXPECT_EQ(RedPixels(moved), 0);
  EXPECT_GT(ChangedShare(seen, moved), 0.0);
}

TEST(RendererTest, CaptionsAreDrawn) {
  env::FetchEnv env(env::FetchTaskByName("FetchReach"));
  Renderer renderer(env, 160, 120);
  env.Reset(0);
  const Frame plain = renderer.Render();
  EXPECT_GT(ChangedShare(plain, renderer.Render({"goal distance", "0.123 m"})), 0.005);
}

TEST(RendererTest, BadSizesAndCamerasAreClearErrors) {
  env::FetchEnv env(env::FetchTaskByName("FetchReach"));
  auto message = [&](int w, int h, const std::string& camera) {
    try {
      Renderer renderer(env, w, h, camera);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(0, 64, kDefaultCamera).find("frame width 0: expected an even number"),
            std::string::npos);
  EXPECT_NE(message(64, 63, kDefaultCamera).find("frame height 63"), std::string::npos);
  const std::string camera = message(64, 64, "top");
  EXPECT_NE(camera.find("--camera top: not a camera of FetchReach"), std::string::npos) << camera;
  EXPECT_NE(camera.find("head_camera_rgb"), std::string::npos) << camera;
  // a camera of the model is accepted and gives another view
  env.Reset(0);
  const Frame head = Renderer(env, 64, 64, "head_camera_rgb").Render();
  EXPECT_GT(ChangedShare(head, Renderer(env, 64, 64).Render()), 0.1);
}

TEST(PngTest, DecodesToTheVeryFrame) {
  env::FetchEnv env(env::FetchTaskByName("FetchReach"));
  env.Reset(0);
  const Frame frame = Renderer(env, 48, 32).Render();
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "cfgail_png_test.png";
  WritePng(path, frame);
  const VideoInfo info = ReadVideoInfo(path);  // FFmpeg reads PNG images too
  EXPECT_EQ(info.codec, "png");
  EXPECT_EQ(info.width, 48);
  EXPECT_EQ(info.height, 32);
  EXPECT_EQ(info.frames, 1);
  EXPECT_EQ(info.first.rgb, frame.rgb);  // lossless
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace cfgail::viz
