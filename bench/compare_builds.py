#!/usr/bin/env python3
"""Frame times of two fastshade builds on the bench scenes, for a change that must not move
them (docs/PERFORMANCE.md, "Frames before and after the architecture change"), or of one
build with two settings (what anti-aliasing costs: the same binary twice, --new-args).

  python3 bench/compare_builds.py BASE_BINARY NEW_BINARY [--threads 1] [--alternations 10]
  python3 bench/compare_builds.py BIN BIN --new-args="--samples 4"

For each case it runs `fastshade bench --json` of the two binaries alternately (base, new,
then new, base, ...), one process a run, 20 frames each, and prints the median of the
runs' medians and the minimum of their minimums with new/base for both: on a shared VM
the minimum moves least. The models come from bench/models (sphere100k.obj and
sphere960.obj by bench/make_models.py) and the 1M-triangle STL from bench/make_stl.py,
written into bench/models when missing."""
import argparse, json, os, statistics, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
models = os.path.join(here, 'models')
scenes = os.path.join(here, 'scenes')


def need(path, make):
    if not os.path.exists(path):
        subprocess.run(make, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('base')
    ap.add_argument('new')
    ap.add_argument('--threads', default='1')
    ap.add_argument('--alternations', type=int, default=10)
    ap.add_argument('--simd-target', default=None, help='e.g. AVX2 on an AVX-512 host')
    ap.add_argument('--base-args', default='', help='bench options of the base runs, e.g. "--samples 1"')
    ap.add_argument('--new-args', default='', help='bench options of the new runs, e.g. "--samples 4"')
    ap.add_argument('--cases', default=None, help='comma-separated case names (default: all)')
    args = ap.parse_args()
    stl = os.path.join(models, 'sphere1m_normals.stl')
    need(stl, [sys.executable, os.path.join(here, 'make_stl.py'), '501', '1000', stl, 'normals'])
    for name in ('sphere100k.obj', 'sphere960.obj'):
        if not os.path.exists(os.path.join(models, name)):
            sys.exit(f'{name} missing: run python3 bench/make_models.py first')
    hd = ['--size', '1920x1080']
    obj = lambda n: [os.path.join(models, n)]
    cases = [
        ('teapot gouraud', [], ['--shading', 'gouraud']),
        ('teapot phong', [], ['--shading', 'phong']),
        ('bunny gouraud', obj('bunny.obj'), ['--shading', 'gouraud', *hd]),
        ('bunny phong', obj('bunny.obj'), ['--shading', 'phong', *hd]),
        ('sphere100k gouraud', obj('sphere100k.obj'), ['--shading', 'gouraud', *hd]),
        ('sphere100k phong', obj('sphere100k.obj'), ['--shading', 'phong', *hd]),
        ('sphere960 gouraud', obj('sphere960.obj'), ['--shading', 'gouraud', *hd]),
        ('sphere960 phong', obj('sphere960.obj'), ['--shading', 'phong', *hd]),
        ('sphere960 increments', obj('sphere960.obj'), ['--shading', 'gouraud', '--method', 'increments', *hd]),
        ('sphere960 sierpinski', obj('sphere960.obj'), ['--shading', 'gouraud', '--method', 'sierpinski', *hd]),
        ('sphere960 slerp', obj('sphere960.obj'), ['--shading', 'phong', '--method', 'slerp', *hd]),
        ('sphere960 hybrid', obj('sphere960.obj'), ['--shading', 'phong', '--method', 'hybrid', *hd]),
        ('highlight ico320', [os.path.join(scenes, 'highlight_ico320.json')], ['--shading', 'gouraud', '--method', 'highlight']),
        ('1M STL gouraud', [stl], ['--shading', 'gouraud', '--size', '800x600']),
        ('1M STL phong', [stl], ['--shading', 'phong', '--size', '800x600']),
    ]
    extra = ['--simd-target', args.simd_target] if args.simd_target else []
    print(f"{'case':22s} {'base med':>9s} {'new med':>9s} {'ratio':>6s} {'base min':>9s} {'new min':>9s} {'ratio':>6s}")
    target = None
    wanted = set(args.cases.split(',')) if args.cases else None
    for name, inp, opts in cases:
        if wanted is not None and name not in wanted:
            continue
        med, low = {'b': [], 'n': []}, {'b': [], 'n': []}
        for r in range(args.alternations):
            for k in ('bn' if r % 2 == 0 else 'nb'):
                exe = args.base if k == 'b' else args.new
                own = (args.base_args if k == 'b' else args.new_args).split()
                out = subprocess.run([exe, 'bench', *inp, *opts, *own, '--threads', args.threads, '--frames', '20', '--json',
                                      *extra],
                                     capture_output=True, text=True, check=True).stdout.strip().splitlines()[-1]
                j = json.loads(out)
                target = j['simd_target']
                med[k].append(j['median_ms'])
                low[k].append(j['min_ms'])
        bm, nm = statistics.median(med['b']), statistics.median(med['n'])
        bl, nl = min(low['b']), min(low['n'])
        print(f'{name:22s} {bm:9.2f} {nm:9.2f} {nm / bm:6.3f} {bl:9.2f} {nl:9.2f} {nl / bl:6.3f}', flush=True)
    print(f'SIMD target {target}, {args.threads} thread(s), {args.alternations} alternations a case')


if __name__ == '__main__':
    main()
