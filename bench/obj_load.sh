#!/bin/bash
# The OBJ load against the render (docs/PERFORMANCE.md, "Loading a model"): alternating
# runs of `fastshade render FILE --size 800x600 --threads 2 --timings` on the tori of
# bench/make_obj.py, for build/release/fastshade and, if given, an older binary (the
# serial OBJ path: build the commit before the parallel reader). Prints the medians.
#   bench/obj_load.sh [OLD_FASTSHADE] [ROUNDS]     (from the repository root; default 7 rounds)
set -euo pipefail
old=${1:-}
rounds=${2:-7}
new=build/release/fastshade
[ -f bench/models/torus1m.obj ] || python3 bench/make_obj.py
out=$(mktemp)
for i in $(seq "$rounds"); do
  for f in torus1m torus1m_normals; do
    for b in new ${old:+old}; do
      bin=$new; [ "$b" = old ] && bin=$old
      line=$("$bin" render "bench/models/$f.obj" --size 800x600 --threads 2 --timings -o /tmp/obj_load.png 2>&1 | grep '^load')
      echo "$f $b $(echo "$line" | sed -E 's/load ([0-9.]+) ms, render ([0-9.]+) ms.*/\1 \2/')" >> "$out"
    done
  done
done
python3 - "$out" <<'PY'
import collections, statistics, sys
runs = collections.defaultdict(list)
for line in open(sys.argv[1]):
    f, b, load, render = line.split()
    runs[(f, b)].append((float(load), float(render)))
for (f, b), v in sorted(runs.items()):
    loads, renders = [x[0] for x in v], [x[1] for x in v]
    print("%-16s %-3s load median %6.0f (min %6.0f) ms, render median %4.0f (min %4.0f) ms, load <= render in %d of %d"
          % (f, b, statistics.median(loads), min(loads), statistics.median(renders), min(renders),
             sum(l <= r for l, r in v), len(v)))
PY
rm -f "$out"
