// env/mujoco_util: owners and error plumbing for the MuJoCo 2.2.2 C API. Models and data live in
// unique_ptrs with their free functions; MuJoCo errors and warnings become cfgail::Error.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

namespace cfgail::env {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Installs process-wide handlers (once): a MuJoCo error throws cfgail::Error, a warning is counted
// and its text kept for CheckWarnings. Every constructor that touches MuJoCo calls it.
void InstallMujocoHandlers();

// Compiles MJCF text through a virtual file named `name`; throws Error with the compiler message.
ModelPtr LoadModelFromString(const std::string& xml, const std::string& name);

// Number of MuJoCo warnings reported to the handler since the process started (for tests).
int MujocoWarningCount();

// Throws Error naming `context` and every warning counted in d->warning (then clears the counters,
// so the data stays usable after a reset).
void CheckWarnings(mjData* d, const std::string& context);

// Body, site, joint or actuator id of `name`; throws Error naming the missing element.
int RequireId(const mjModel* m, mjtObj type, const std::string& name);

}  // namespace cfgail::env
