#!/usr/bin/env bash
# Installs what is missing (Debian 12, apt-get, non-interactive) and builds the Release
# tree in build/. Safe to run again: a second run installs nothing and rebuilds only
# what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config git   # toolchain
  libboost-math-dev                      # Boost.Math (+ Multiprecision, Quadrature): tests, baseline
  catch2                                 # Catch2 v2 tests
  ocl-icd-opencl-dev opencl-headers      # OpenCL loader and headers (kernels/)
  pocl-opencl-icd clinfo                 # PoCL: OpenCL on the CPU, so the kernels run anywhere
  libosmesa6-dev libgl-dev               # OSMesa (headless OpenGL 3.3 core) and GL headers
  libstb-dev                             # PNG writing and reading
  libtinyexr-dev                         # OpenEXR writing (the lut command's float tables)
  libpng-dev                             # 16-bit PNG writing and reading (lut tables, tests)
  libglfw3-dev libimgui-dev              # the window and its UI (Dear ImGui 1.86)
  fonts-dejavu-core                      # DejaVu Sans for the figures
  pybind11-dev python3-dev python3-numpy # the Python module sss_sphere
  python3-pytest                         # its tests
  python3-scipy                          # the bench's scipy peer (bench/scipy_peer.py)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Debian's python3, for which the packages above are installed (a python3 of pyenv or conda
# earlier on PATH would lack them).
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build build -j "$(nproc)"
