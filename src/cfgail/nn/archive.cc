#include "cfgail/nn/archive.h"

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"

namespace cfgail::nn {

void SaveArchive(torch::serialize::OutputArchive& archive, const std::string& signature,
                 const std::string& path) {
  archive.write("signature", c10::IValue(signature));
  // serialised in memory, so a failed write is one checked call (no stream throwing from a
  // destructor)
  std::string bytes;
  archive.save_to([&bytes](const void* data, size_t size) {
    bytes.append(static_cast<const char*>(data), size);
    return size;
  });
  WriteFileAtomic(path, bytes);
}

void LoadArchive(const std::string& path, const std::string& what, const std::string& signature,
                 const std::function<void(torch::serialize::InputArchive&)>& read) {
  const std::string bytes = ReadFile(path);
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(bytes.data(), bytes.size());
    // the architecture must match before any tensor is read
    c10::IValue stored;
    if (archive.try_read("signature", stored) &&
        (!stored.isString() || stored.toStringRef() != signature)) {
      throw Error(path + ": checkpoint is " +
                  (stored.isString() ? stored.toStringRef() : "not a " + what) + ", expected " +
                  signature);
    }
    read(archive);
  } catch (const c10::Error& e) {
    throw Error(path + ": not a readable " + what + " checkpoint (" + e.what_without_backtrace() +
                ")");
  }
}

}  // namespace cfgail::nn
