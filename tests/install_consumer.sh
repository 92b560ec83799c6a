#!/usr/bin/env bash
# Installs the built project into a scratch prefix, builds examples/consumer against it
# with find_package(fastshade), and runs the result.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
# A sanitizer build's library needs its runtime in the consumer's link as well.
flags=()
cache="$build_dir/CMakeCache.txt"
if grep -q "^FASTSHADE_SANITIZE:BOOL=ON" "$cache"; then
  flags=(-DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined,float-cast-overflow")
elif grep -q "^FASTSHADE_TSAN:BOOL=ON" "$cache"; then
  flags=(-DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread")
fi
cmake -S "$source_dir/examples/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" "${flags[@]}" > "$work/configure.log"
cmake --build "$work/build" -j2 > "$work/build.log"
"$work/build/render_model" "$source_dir/tests/data/models/cube.obj" "$work/cube.png"
test -s "$work/cube.png"
"$work/prefix/bin/fastshade" render "$source_dir/tests/data/models/cube.obj" -o "$work/cli.png" --size 64x48
test -s "$work/cli.png"
echo "installed package builds and renders"
