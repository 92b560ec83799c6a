#!/usr/bin/env bash
# The Phong methods' figures of docs/PERFORMANCE.md ("Phong methods"): every method of
# `--shading phong` on the bunny, the 100k-triangle sphere and a scene of large smooth
# triangles (the 960-triangle sphere filling the frame), 1920x1080, at 1 thread and at all
# threads, on the best SIMD target and on SSE4; each with the default specular evaluator
# (auto for the accelerated methods) and with exact pow for all: each run's --json lines in
# OUT_DIR and, with Debian's python3-matplotlib, its quality-speed plot
# (bench/plot_quality_speed.py).
#   bash bench/phong_methods.sh [BUILD_DIR] [OUT_DIR]     (defaults: build/release, out/phong)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
out="${2:-out/phong}"
mkdir -p "$out"
[ -f bench/models/sphere100k.obj ] || python3 bench/make_models.py
fs="$build/fastshade"
for input in bench/models/bunny.obj bench/models/sphere100k.obj bench/scenes/phong_large.json; do
  name="$(basename "${input%.*}")"
  for target in best SSE4; do
    sel=()
    [ "$target" = best ] || sel=(--simd-target "$target")
    for spec in default exact; do
      specOpt=()
      [ "$spec" = default ] || specOpt=(--specular exact)
      echo "== $name, SIMD $target, specular $spec"
      base="$out/${name}_${target}_${spec}"
      "$fs" bench "$input" --size 1920x1080 --shading phong --method all --tolerances 1,2,4,8 \
        --frames 20 --warmup 2 "${sel[@]}" "${specOpt[@]}" --json > "$base.json"
      cat "$base.json"
      if /usr/bin/python3 -c "import matplotlib" 2> /dev/null; then
        /usr/bin/python3 bench/plot_quality_speed.py "$base.json" -o "$base.png"
      fi
    done
  done
done
