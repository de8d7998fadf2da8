// SHA-256 (FIPS 180-4) of a byte string or a file, as lowercase hex: the integrity check that
// datasets (metadata.json's main_data_sha256) and checkpoints record for their files.
#pragma once

#include <filesystem>
#include <string>

namespace cfgail {

// The 64-character lowercase hex digest of `bytes`.
std::string Sha256Hex(const std::string& bytes);

// The digest of the file at `path`, read in blocks; throws Error naming the path and the OS
// reason when it cannot be opened or read.
std::string Sha256HexOfFile(const std::filesystem::path& path);

}  // namespace cfgail
