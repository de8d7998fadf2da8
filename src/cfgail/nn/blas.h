// The BLAS that LibTorch computes with, as runs record it (no LibTorch include).
#pragma once

#include <string>

namespace cfgail::nn {

// The kernel set OpenBLAS chose for this CPU (its openblas_get_corename: "Haswell", "SkylakeX",
// ...; the OPENBLAS_CORETYPE environment variable overrides the choice), or "unknown" when LibTorch
// runs on another BLAS. Float results depend on it: one seed gives one run only on one core.
std::string BlasCore();

}  // namespace cfgail::nn
