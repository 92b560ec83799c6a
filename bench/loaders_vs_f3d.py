#!/usr/bin/env python3
"""The loaders' figures of docs/PERFORMANCE.md ("Loading a model"), on the 1M-triangle
tori (bench/make_gltf.py, make_ply.py, make_obj.py) and the 1M-triangle binary STL
(make_stl.py), at 800x600 on 2 threads:
  - load and render from `fastshade render --timings`, medians of --runs runs;
  - the whole process of fastshade against f3d (f3d --output, under one Xvfb server started
    here, so that its start is not counted), by hyperfine in blocks: all runs of one
    tool, then all of the other, twice, in both orders (on these VMs a process that
    follows one that freed much memory pays to fault it back in);
  - `cat FILE > /dev/null` from the page cache.
  python3 bench/loaders_vs_f3d.py [--binary build/release/fastshade] [--runs 7] [--no-f3d]
Needs hyperfine, and f3d with xvfb (apt-get install f3d xvfb) unless --no-f3d."""
import argparse, json, os, re, statistics, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))
models = os.path.join(here, 'models')
FILES = ['torus1m.glb', 'torus1m_binary.ply', 'torus1m_ascii.ply', 'torus1m.obj', 'torus1m_normals.obj',
         'sphere1m_normals.stl']


def make_missing():
    py = sys.executable
    steps = [('torus1m.glb', [py, os.path.join(here, 'make_gltf.py')]),
             ('torus1m_binary.ply', [py, os.path.join(here, 'make_ply.py')]),
             ('torus1m.obj', [py, os.path.join(here, 'make_obj.py')]),
             ('sphere1m_normals.stl', [py, os.path.join(here, 'make_stl.py'), '501', '1000',
                                       os.path.join(models, 'sphere1m_normals.stl'), 'normals'])]
    for name, cmd in steps:
        if not os.path.exists(os.path.join(models, name)):
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def hyperfine_median(cmd, runs, env=None):
    with tempfile.NamedTemporaryFile(suffix='.json') as out:
        subprocess.run(['hyperfine', '-N', '-w', '2', '-r', str(runs), '--export-json', out.name, cmd],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
        return statistics.median(json.load(open(out.name))['results'][0]['times']) * 1000


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--binary', default=os.path.join(here, '..', 'build', 'release', 'fastshade'))
    ap.add_argument('--runs', type=int, default=7)
    ap.add_argument('--no-f3d', action='store_true')
    args = ap.parse_args()
    make_missing()
    out_png = os.path.join(tempfile.gettempdir(), 'loaders_vs_f3d.png')
    xvfb = None
    env = dict(os.environ)
    if not args.no_f3d:
        env['DISPLAY'] = ':97'
        xvfb = subprocess.Popen(['Xvfb', ':97', '-screen', '0', '1024x768x24'], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)
        time.sleep(1.0)
    print('| file | size | load ms | render ms | load/render | cat ms | fastshade process ms | f3d process ms | f3d/fastshade |')
    print('|---|---:|---:|---:|---:|---:|---:|---:|---:|')
    try:
        for name in FILES:
            path = os.path.join(models, name)
            # One sample a pixel: f3d's default (no anti-aliasing), and load is what is measured.
            fs = f'{args.binary} render {path} --size 800x600 --threads 2 --samples 1 -o {out_png}'
            loads, renders = [], []
            for _ in range(args.runs):
                err = subprocess.run(fs.split() + ['--timings'], capture_output=True, text=True, check=True).stderr
                m = re.search(r'load ([\d.]+) ms, render ([\d.]+) ms', err)
                loads.append(float(m.group(1)))
                renders.append(float(m.group(2)))
            load, render = statistics.median(loads), statistics.median(renders)
            subprocess.run(['cat', path], stdout=subprocess.DEVNULL)
            t = time.perf_counter()
            for _ in range(args.runs):
                subprocess.run(['cat', path], stdout=subprocess.DEVNULL)
            cat = (time.perf_counter() - t) / args.runs * 1000
            ours = theirs = None
            if not args.no_f3d:
                f3d = f'f3d {path} --output {out_png} --resolution 800,600'
                a1 = hyperfine_median(fs, args.runs)
                b1 = hyperfine_median(f3d, args.runs, env)
                b2 = hyperfine_median(f3d, args.runs, env)
                a2 = hyperfine_median(fs, args.runs)
                ours, theirs = statistics.mean([a1, a2]), statistics.mean([b1, b2])
            size = os.path.getsize(path) / 1e6
            f3dcols = (f'{ours:.0f} | {theirs:.0f} | {theirs / ours:.1f}' if ours else '- | - | -')
            print(f'| {name} | {size:.0f} MB | {load:.0f} | {render:.0f} | {load / render:.2f} | {cat:.0f} | {f3dcols} |',
                  flush=True)
    finally:
        if xvfb:
            xvfb.terminate()


if __name__ == '__main__':
    main()
