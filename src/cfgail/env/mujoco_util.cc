#include "cfgail/env/mujoco_util.h"

#include <array>
#include <atomic>
#include <cstring>
#include <mutex>

#include "cfgail/core/error.h"

namespace cfgail::env {
namespace {

std::atomic<int> warning_count{0};
thread_local std::string last_warning;

// a MuJoCo error must not return: throwing unwinds through MuJoCo's C frames (GCC eh_frame tables)
void ThrowMujocoError(const char* message) { throw Error(std::string("MuJoCo error: ") + message); }

void RecordMujocoWarning(const char* message) {
  ++warning_count;
  last_warning = message;
}

const char* WarningName(int warning) {
  static const std::array<const char*, mjNWARNING> kNames = {
      "INERTIA", "CONTACTFULL", "CNSTRFULL", "VGEOMFULL",
      "BADQPOS", "BADQVEL",     "BADQACC",   "BADCTRL"};
  return kNames[warning];
}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowMujocoError;
    mju_user_warning = RecordMujocoWarning;
  });
}

ModelPtr LoadModelFromString(const std::string& xml, const std::string& name) {
  InstallMujocoHandlers();
  // the VFS holds fixed-size name tables (about 2 MB), so it lives on the heap
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw Error("MuJoCo VFS: cannot create " + name);
  }
  const int file = mj_findFileVFS(vfs.get(), name.c_str());
  std::memcpy(vfs->filedata[file], xml.data(), xml.size());
  std::array<char, 1000> error{};
  ModelPtr model(mj_loadXML(name.c_str(), vfs.get(), error.data(), error.size()));
  mj_deleteVFS(vfs.get());
  if (!model) throw Error("MJCF " + name + ": " + error.data());
  return model;
}

int MujocoWarningCount() { return warning_count.load(); }

void CheckWarnings(mjData* d, const std::string& context) {
  std::string names;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d->warning[i].number == 0) continue;
    names += std::string(names.empty() ? "" : ", ") + WarningName(i) + " (x" +
             std::to_string(d->warning[i].number) + ")";
    d->warning[i].number = 0;
  }
  if (!names.empty()) {
    throw Error(context + ": MuJoCo warning " + names + ": " + last_warning);
  }
}

int RequireId(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    throw Error(std::string("model has no ") + mju_type2Str(type) + " named '" + name + "'");
  }
  return id;
}

}  // namespace cfgail::env
