#!/usr/bin/env bash
# One-step set-up on Debian 12: installs every dependency from Debian's packages, builds
# fastshade in release mode, installs it into /usr/local (the command, the library with its
# headers and CMake package, the Python module, the plot scripts, the desktop thumbnailer and
# its MIME types) and renders the built-in scene to
# fastshade.png with the installed command.
#   bash scripts/setup.sh            # deps + build + render
#   bash scripts/setup.sh --deps     # only the packages (what CI and the tests need)
set -euo pipefail
cd "$(dirname "$0")/.."

# The one list of what fastshade needs. Build: compiler, CMake, Highway (SIMD), oneTBB
# (threads), assimp (models), tinyobjloader (OBJ, faster than assimp's), libspng (PNG), nlohmann-json (scene files), CLI11 (command
# line). Tests and benchmarks: GoogleTest, Google Benchmark, Mesa's llvmpipe through
# OSMesa (the independent reference renderer), hyperfine, clang-14 with its runtimes for
# the libFuzzer targets (tests/fuzz). Plots: matplotlib (bench/plot_*.py).
PACKAGES=(
  build-essential cmake pkg-config git
  libhwy-dev libtbb-dev libassimp-dev libtinyobjloader-dev libspng-dev nlohmann-json3-dev libcli11-dev
  libsimdjson-dev libdraco-dev  # the glTF reader: its JSON, and KHR_draco_mesh_compression
  libgtest-dev libgmock-dev libbenchmark-dev
  libosmesa6-dev libgl-dev
  hyperfine
  bubblewrap shared-mime-info  # the thumbnailer test: the installed entry in a sandbox, as GNOME runs it
  clang-14 libclang-rt-14-dev
  python3-matplotlib
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module and its tests
  python3-distributed  # fastshade.batch on Dask
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "Installing: ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ "${1:-}" = "--deps" ] && exit 0

cmake --preset release
cmake --build --preset release -j"$(nproc)"
$SUDO cmake --install build/release --prefix /usr/local
# The MIME types of share/mime/packages/fastshade.xml (PLY, Collada, FBX, ...) for the desktop's thumbnails.
$SUDO update-mime-database /usr/local/share/mime
/usr/local/bin/fastshade render -o fastshade.png
/usr/bin/python3 -c "import fastshade" || { echo "setup: the installed Python module does not import" >&2; exit 1; }
echo "Installed fastshade into /usr/local; rendered the built-in scene to $(pwd)/fastshade.png"
