#include "cfgail/viz/png.h"

#include <zlib.h>

#include <string>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"

namespace cfgail::viz {
namespace {

void AppendU32(std::string& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8)
    out.push_back(static_cast<char>((v >> shift) & 0xff));
}

// one chunk: length, type, data, CRC-32 of type and data
void AppendChunk(std::string& out, const char* type, const std::string& data) {
  AppendU32(out, static_cast<uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out += body;
  AppendU32(out, static_cast<uint32_t>(
                     crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size())));
}

}  // namespace

std::string EncodePng(const Frame& frame) {
  // the scanlines, each led by filter type 1 (sub: each byte less the pixel to its left, which
  // smooth renders compress well)
  const size_t row = static_cast<size_t>(frame.width) * 3;
  std::string raw;
  raw.reserve((row + 1) * frame.height);
  for (int y = 0; y < frame.height; ++y) {
    const uint8_t* line = &frame.rgb[y * row];
    raw.push_back('\x01');
    for (size_t x = 0; x < row; ++x) {
      raw.push_back(
          static_cast<char>(x < 3 ? line[x] : static_cast<uint8_t>(line[x] - line[x - 3])));
    }
  }
  uLongf packed_size = compressBound(raw.size());
  std::string packed(packed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 6) != Z_OK) {
    throw Error("PNG: zlib could not compress a " + std::to_string(frame.width) + "x" +
                std::to_string(frame.height) + " frame");
  }
  packed.resize(packed_size);
  // signature, IHDR (size, 8 bits, colour type 2 = RGB), IDAT, IEND
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string header;
  AppendU32(header, static_cast<uint32_t>(frame.width));
  AppendU32(header, static_cast<uint32_t>(frame.height));
  header += std::string("\x08\x02\x00\x00\x00", 5);
  AppendChunk(png, "IHDR", header);
  AppendChunk(png, "IDAT", packed);
  AppendChunk(png, "IEND", "");
  return png;
}

void WritePng(const std::filesystem::path& path, const Frame& frame) {
  WriteFileAtomic(path, EncodePng(frame));
}

}  // namespace cfgail::viz
