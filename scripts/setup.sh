#!/usr/bin/env bash
# Installs every Debian package that cfgail's build, tests, benchmarks and figures need, then
# configures and builds into build/. Idempotent: run it again at any time.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config
  clang-format                        # the committed .clang-format, checked by CodeShapeTest
  libmujoco-dev libqhull-dev          # MuJoCo 2.2.2 (its CMake config needs qhull)
  libtorch-dev libopenblas0-pthread   # LibTorch; without OpenBLAS it runs on the reference BLAS
  libhdf5-dev zlib1g-dev              # Minari-layout datasets; gzipped reward samples
  libcli11-dev nlohmann-json3-dev     # command line, JSON
  libgtest-dev libbenchmark-dev       # tests, benchmarks
  libegl-dev libegl-mesa0 libgl1-mesa-dri  # offscreen rendering: headless EGL, Mesa's llvmpipe
  libavcodec-dev libavformat-dev libswscale-dev  # MP4 videos (H.264 by libx264)
  pybind11-dev python3-dev            # the Python module
  libopenmpi-dev openmpi-bin          # data-parallel training over MPI (mpirun -np N cfgail train)
  python3 python3-h5py python3-numpy python3-matplotlib  # dataset interop test, figures
  python3-torch                       # a policy's state_dict in torch (the Python module's test)
  python3-venv                        # .venv/: the pinned Python stack of the tests (below)
)

# install only what is missing (apt-get update first, as a fresh machine has no lists)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# .venv/: gymnasium, minari, gymnasium-robotics, mujoco, h5py and numpy at the versions of
# python/requirements-test.txt, for the tests that meet cfgail in a Python user's stack and the
# one that builds and installs its wheel (made again when the requirements change)
if ! cmp -s python/requirements-test.txt .venv/requirements-test.txt 2>/dev/null; then
  rm -rf .venv
  /usr/bin/python3 -m venv .venv
  .venv/bin/pip install -q --disable-pip-version-check -r python/requirements-test.txt
  # numpy's wheel, for the fresh venv into which tests/python/install_test.py installs cfgail
  .venv/bin/pip download -q --disable-pip-version-check --no-deps -d .venv/wheels \
    "$(grep '^numpy==' python/requirements-test.txt)"
  cp python/requirements-test.txt .venv/requirements-test.txt
fi

# configure and build (Release, Ninja, at most two jobs: a LibTorch unit needs > 1 GB)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2
echo "cfgail built: build/apps/cfgail/cfgail"
