// viz/png: one RGB frame as a PNG file (8-bit truecolour, the sub filter, zlib-compressed), written
// atomically (core/files.h).
#pragma once

#include <filesystem>

#include "cfgail/viz/renderer.h"

namespace cfgail::viz {

// The PNG bytes of `frame`.
std::string EncodePng(const Frame& frame);

// Writes EncodePng(frame) to `path` atomically; throws Error naming the path.
void WritePng(const std::filesystem::path& path, const Frame& frame);

}  // namespace cfgail::viz
