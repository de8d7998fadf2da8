// gzip in memory (zlib): files cfgail writes compressed are built as bytes and then written
// atomically; the header carries no name and no timestamp, so the same content gives the same
// file.
#pragma once

#include <string>

namespace cfgail {

// `bytes` as one gzip member.
std::string Gzip(const std::string& bytes);

// The content of gzip data (one or more members); Error "<what>: not valid gzip data (...)".
std::string Gunzip(const std::string& data, const std::string& what);

}  // namespace cfgail
