#!/usr/bin/env bash
# The image matrix of docs/PERFORMANCE.md ("Frames before and after the architecture
# change"): every input under 8 MB of bench/models, bench/scenes and tests/data/models (and the
# built-in scene) x every method x six option sets, at 320x240 on 2 threads, rendered by
# two builds; prints how many renders are byte-identical and names the others.
#   bash bench/image_matrix.sh BASE_BINARY NEW_BINARY [OUTDIR]
# (bench/scenes/phong_large.json needs bench/models/sphere960.obj: python3 bench/make_models.py)
set -uo pipefail
[ $# -ge 2 ] || { echo "usage: bash bench/image_matrix.sh BASE_BINARY NEW_BINARY [OUTDIR]" >&2; exit 2; }
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${3:-$(mktemp -d)}"
mapfile -t inputs < <(echo builtin; find "$root/bench/models" "$root/bench/scenes" "$root/tests/data/models" -type f -size -8M | sort |
  grep -E '\.(obj|ply|stl|gltf|glb|json)$')
methods=(flat:face gouraud:reference gouraud:increments gouraud:evenodd gouraud:lanes gouraud:sierpinski
  gouraud:highlight phong:exact phong:fast-rsqrt phong:adaptive-normalize phong:slerp phong:hybrid)
opts=("" "--adaptive" "--perspective-correct" "--two-sided" "--cull none" "--specular schlick")
for side in base new; do
  bin=$1; [ $side = new ] && bin=$2
  mkdir -p "$out/$side"
  for input in "${inputs[@]}"; do
    arg=$input; [ "$input" = builtin ] && arg=""
    for m in "${methods[@]}"; do
      for o in "${opts[@]}"; do
        name="$(echo "${input#"$root"/}" | tr / _)_${m/:/_}_$(echo "$o" | tr -d ' -')"
        # shellcheck disable=SC2086
        "$bin" render $arg --shading "${m%%:*}" --method "${m#*:}" $o --size 320x240 --threads 2 \
          -o "$out/$side/$name.png" >/dev/null 2>"$out/$side/$name.err"
      done
    done
  done
done
same=0 differ=0 only_new=0 only_base=0
for f in "$out"/new/*.png "$out"/base/*.png; do
  n=$(basename "$f"); [ -e "$out/base/$n" ] && [ -e "$out/new/$n" ] && [ "${f#"$out"/new/}" = "$n" ] || continue
  if cmp -s "$out/base/$n" "$out/new/$n"; then same=$((same + 1)); else differ=$((differ + 1)); echo "differs: $n"; fi
done
for f in "$out"/new/*.png; do [ -e "$out/base/$(basename "$f")" ] || only_new=$((only_new + 1)); done
for f in "$out"/base/*.png; do [ -e "$out/new/$(basename "$f")" ] || only_base=$((only_base + 1)); done
echo "$same identical, $differ differ, $only_new rendered only by the new build, $only_base only by the base build ($out)"
[ "$differ" -eq 0 ]
