#include "cfgail/nn/blas.h"

#include <dlfcn.h>

namespace cfgail::nn {

std::string BlasCore() {
  // looked up, not linked, so that builds on other BLASes still link
  using CoreName = char* (*)();
  auto core = reinterpret_cast<CoreName>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  return core != nullptr ? std::string(core()) : "unknown";
}

}  // namespace cfgail::nn
