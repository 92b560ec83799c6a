#!/usr/bin/env bash
# Runs the whole test suite: installs missing dependencies, builds with warnings as
# errors (the "ci" preset) and runs every test through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --deps
cmake --preset ci
cmake --build --preset ci -j"$(nproc)"
ctest --preset ci -j"$(nproc)"
