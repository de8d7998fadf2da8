#include "cfgail/nn/blas.h"

#include <cpuid.h>
#include <dlfcn.h>
#include <torch/torch.h>

#include <cstdlib>

namespace cfgail::nn {

std::string BlasCore() {
  // looked up, not linked, so that builds on other BLASes still link
  using CoreName = char* (*)();
  auto core = reinterpret_cast<CoreName>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  if (core == nullptr) return "unknown";
  const std::string name = core();
  // an AVX-512 kernel set named by OPENBLAS_CORETYPE on a CPU that cannot execute AVX-512: the
  // name alone would claim kernels that cannot be what runs
  for (const char* avx512 : {"SkylakeX", "Cooperlake", "SapphireRapids"}) {
    if (name == avx512 && !__builtin_cpu_supports("avx512f")) {
      return name +
             " (as OPENBLAS_CORETYPE names it; this CPU cannot execute AVX-512, so its "
             "products do not run these kernels: pick a core it has, e.g. Haswell)";
    }
  }
  return name;
}

namespace {

// the CPU's bfloat16 product instructions (CPUID leaf 7): AVX-512 BF16 (subleaf 1, EAX bit 5) or
// AMX-BF16 (subleaf 0, EDX bit 22); "" when it has neither
std::string CpuBf16Feature() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (__get_cpuid_count(7, 1, &a, &b, &c, &d) && (a & (1u << 5)) &&
      __builtin_cpu_supports("avx512f")) {
    return "AVX-512 BF16";
  }
  if (__get_cpuid_count(7, 0, &a, &b, &c, &d) && (d & (1u << 22))) return "AMX-BF16";
  return "";
}

Bf16Products DecideBf16Path() {
  const char* emulate = std::getenv("CFGAIL_NO_NATIVE_BF16");
  if (emulate != nullptr && std::string(emulate) == "1") {
    at::globalContext().setUserEnabledMkldnn(false);
    return {false,
            "emulated (CFGAIL_NO_NATIVE_BF16=1: oneDNN off, as on a CPU without native "
            "bfloat16)"};
  }
  const std::string feature = CpuBf16Feature();
  if (feature.empty()) return {false, "emulated (this CPU has neither AVX-512 BF16 nor AMX-BF16)"};
  if (!at::hasMKLDNN()) return {false, "emulated (LibTorch is built without oneDNN)"};
  if (!at::globalContext().userEnabledMkldnn()) return {false, "emulated (oneDNN is switched off)"};
  return {true, "native (" + feature + ", oneDNN)"};
}

}  // namespace

const Bf16Products& Bf16ProductPath() {
  static const Bf16Products path = DecideBf16Path();
  return path;
}

}  // namespace cfgail::nn
