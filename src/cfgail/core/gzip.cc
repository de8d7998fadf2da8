#include "cfgail/core/gzip.h"

#include <zlib.h>

#include "cfgail/core/error.h"

namespace cfgail {
namespace {

constexpr int kGzipWindow = 15 + 16;  // zlib's window bits for a gzip wrapper
constexpr int kAnyWindow = 15 + 32;   // inflate: gzip or zlib, detected
constexpr size_t kChunk = 1 << 16;

// Runs `step` (deflate or inflate on `z`) into chunks appended to `out` while it returns Z_OK
// (and, for inflate, has input left); returns its last status.
template <typename Step>
int Drain(z_stream& z, std::string& out, Step step) {
  int status = Z_OK;
  while (status == Z_OK) {
    const size_t used = out.size();
    out.resize(used + kChunk);
    z.next_out = reinterpret_cast<Bytef*>(&out[used]);
    z.avail_out = kChunk;
    status = step();
    out.resize(used + kChunk - z.avail_out);
    if (status == Z_BUF_ERROR && z.avail_in == 0) break;
  }
  return status;
}

}  // namespace

std::string Gzip(const std::string& bytes) {
  z_stream z{};
  if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, kGzipWindow, 8, Z_DEFAULT_STRATEGY) !=
      Z_OK) {
    throw Error("gzip: zlib could not start");
  }
  std::string out;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = static_cast<uInt>(bytes.size());
  // deflate until the stream ends, a chunk of output at a time
  const int status = Drain(z, out, [&z] { return deflate(&z, Z_FINISH); });
  deflateEnd(&z);
  if (status != Z_STREAM_END) throw Error("gzip: compression failed");
  return out;
}

std::string Gunzip(const std::string& data, const std::string& what) {
  std::string out;
  size_t pos = 0;
  // one member after another, as gzip -d reads concatenated members
  while (pos < data.size()) {
    z_stream z{};
    if (inflateInit2(&z, kAnyWindow) != Z_OK) throw Error(what + ": zlib could not start");
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data() + pos));
    z.avail_in = static_cast<uInt>(data.size() - pos);
    const int status = Drain(z, out, [&z] { return inflate(&z, Z_NO_FLUSH); });
    const std::string reason = z.msg ? z.msg : "truncated";
    pos = data.size() - z.avail_in;
    inflateEnd(&z);
    if (status != Z_STREAM_END) throw Error(what + ": not valid gzip data (" + reason + ")");
  }
  return out;
}

}  // namespace cfgail
