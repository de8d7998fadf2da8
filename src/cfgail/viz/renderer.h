// viz/renderer: MuJoCo's offscreen renderer on a FetchEnv's current state. Owns a headless GL
// context, a copy of the model with an offscreen buffer of the frame size, the scene and MuJoCo's
// render context. The goal is drawn as Gymnasium-Robotics' Fetch tasks draw it: the model's site
// target0 (a red sphere of radius 2 cm) moved to the desired goal. The default view is
// Gymnasium-Robotics' Fetch camera (distance 2.5 m, azimuth 132, elevation -14, looking at
// (1.3, 0.75, 0.55)); a camera of the model can be named instead. Text is drawn with MuJoCo's
// own font in the top-left corner.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cfgail/env/fetch_env.h"

namespace cfgail::viz {

// An RGB image, rows top to bottom: rgb [height * width * 3].
struct Frame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};

// What a frame shows beside the scene: two columns of text lines (labels, values), "\n"-separated.
struct Caption {
  std::string labels, values;
};

// The name of the default (free) view, which --camera also accepts.
inline constexpr const char* kDefaultCamera = "default";

class Renderer {
 public:
  // A renderer of frames width x height (each even, 16..4096) of `env`'s model, seen from
  // `camera` (kDefaultCamera or a camera of the model). Throws Error naming a bad size or an
  // unknown camera (listing the model's cameras), or the step of the GL set-up that failed.
  Renderer(env::FetchEnv& env, int width, int height, const std::string& camera = kDefaultCamera);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The env's current state with its goal and `caption`.
  Frame Render(const Caption& caption = {});
  // The GL vendor and platform in use.
  const std::string& Backend() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfgail::viz
