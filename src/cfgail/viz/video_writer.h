// viz/video_writer: RGB frames into an H.264 MP4 file with FFmpeg's libraries (libavformat muxes,
// libavcodec encodes with libx264, libswscale converts RGB to YUV 4:2:0), and VideoInfo, which
// decodes a video file with the same libraries to count its frames. The writer writes the path it
// is given; callers make the write atomic (core/files.h WriteFileAtomicWith). VideoInfo reads
// PNG images too (one frame).
#pragma once

#include <filesystem>
#include <memory>

#include "cfgail/viz/renderer.h"

namespace cfgail::viz {

class VideoWriter {
 public:
  // Opens `path` for an MP4 of width x height (even) frames at `fps`; throws Error naming the path
  // and FFmpeg's reason.
  VideoWriter(const std::filesystem::path& path, int width, int height, int fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Encodes one frame of the writer's size; throws Error on another size.
  void Add(const Frame& frame);
  // Flushes the encoder and writes the MP4 index; the file is complete after it.
  void Finish();
  int Frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A video file as its decoder sees it.
struct VideoInfo {
  int width = 0, height = 0;
  int frames = 0;  // frames decoded
  std::string codec;
  double fps = 0.0;  // the stream's average frame rate
  Frame first;       // the first frame decoded, as RGB
};

// Decodes every frame of the first video stream of `path`; throws Error naming the path when it
// cannot be opened or decoded.
VideoInfo ReadVideoInfo(const std::filesystem::path& path);

}  // namespace cfgail::viz
