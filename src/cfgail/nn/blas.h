// The kernels LibTorch computes with, as runs record them (no LibTorch include): the BLAS core of
// float32 products, and whether bfloat16 products run natively.
#pragma once

#include <string>

namespace cfgail::nn {

// The kernel set OpenBLAS chose for this CPU (its openblas_get_corename: "Haswell", "SkylakeX",
// ...; the OPENBLAS_CORETYPE environment variable overrides the choice; an AVX-512 set it names
// on a CPU without AVX-512 comes with a note that those kernels are not what runs), or "unknown"
// when LibTorch runs on another BLAS. Float results depend on it: one seed gives one run only on
// one core.
std::string BlasCore();

// The one answer to "does this process compute bfloat16 products natively?", from the path they
// take: LibTorch sends them to oneDNN, which computes them natively on a CPU with AVX-512 BF16
// or AMX-BF16; anywhere else (another CPU, oneDNN off or absent) LibTorch emulates them: a
// training cycle took 21.5-22.8x float32's time (cfgail bench update --bf16 on, each method).
// `text` says which and why: "native (AVX-512 BF16, oneDNN)" or "emulated (this CPU has neither
// AVX-512 BF16 nor AMX-BF16)".
// CFGAIL_NO_NATIVE_BF16=1 in the environment makes the process behave as on a CPU without them:
// oneDNN is switched off (LibTorch's own switch), so bfloat16 products take the emulated path,
// and the answer is "emulated". Decided once per process, before its first bfloat16 product.
struct Bf16Products {
  bool native = false;
  std::string text;
};
const Bf16Products& Bf16ProductPath();

}  // namespace cfgail::nn
