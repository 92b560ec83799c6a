#!/usr/bin/env python3
"""fastshade against Mesa's llvmpipe, side by side (docs/PERFORMANCE.md).

  python3 bench/compare_llvmpipe.py [--build build/release] [--runs 5] [--frames 30]

For each scene (Stanford bunny, 100k-triangle UV sphere, 960-triangle UV sphere; 1920x1080,
shininess 64, automatic camera framing the model) and mode (flat, gouraud, phong):
 1. renders one image with each renderer and checks they agree (PSNR >= 40 dB); a pair that
    does not agree is reported and not timed;
 2. times both, alternating A B A B ... (--runs each), each run a separate process that
    renders a warm-up frame and then --frames frames (fastshade bench / fastshade_osmesa
    --frames, which does one glFinish per frame with the mesh in a static vertex buffer);
 3. prints per scene, mode and thread count the median over runs of each renderer's median
    ms per frame, the speedup (llvmpipe ms / fastshade ms), Mtriangles/s and Mpixels/s.
The same thread count is given to both (fastshade --threads, LP_NUM_THREADS for llvmpipe).
Models are made by bench/make_models.py (the bunny comes from the npm package `bunny`).
"""
import argparse, json, math, os, statistics, subprocess, sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENES = [("bunny", "bunny.obj"), ("sphere100k", "sphere100k.obj"), ("sphere960", "sphere960.obj")]
MODES = ["flat", "gouraud", "phong"]
WIDTH, HEIGHT, SHININESS = 1920, 1080, 64


def ensure_models():
    models = os.path.join(HERE, "models")
    if all(os.path.exists(os.path.join(models, f)) for _, f in SCENES):
        return
    if not os.path.exists(os.path.join(HERE, "node_modules", "bunny")):
        subprocess.run(["npm", "install", "--no-save", "--prefix", HERE, "bunny"], check=True,
                       stdout=subprocess.DEVNULL)
    subprocess.run([sys.executable, os.path.join(HERE, "make_models.py"), os.path.join(HERE, "node_modules")],
                   check=True)


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    # P6 <w> <h> <maxval> then one whitespace byte, then RGB.
    parts, pos = [], 0
    while len(parts) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        parts.append(data[start:pos])
    return int(parts[1]), int(parts[2]), data[pos + 1:]


def psnr(a, b):
    (wa, ha, pa), (wb, hb, pb) = a, b
    if (wa, ha) != (wb, hb):
        return 0.0, 255
    se, worst = 0, 0
    for x, y in zip(pa, pb):
        d = x - y
        se += d * d
        if abs(d) > worst:
            worst = abs(d)
    if se == 0:
        return float("inf"), 0
    return 10 * math.log10(255.0 ** 2 / (se / len(pa))), worst


def common_args(mode):
    return ["--shading", mode, "--size", f"{WIDTH}x{HEIGHT}", "--shininess", str(SHININESS)]


def run_json(cmd, env=None):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--threads", default="2,1")
    ap.add_argument("--scenes", default=",".join(s for s, _ in SCENES))
    ap.add_argument("--modes", default=",".join(MODES))
    ap.add_argument("--json", help="also write the results here")
    args = ap.parse_args()

    fastshade = os.path.join(args.build, "fastshade")
    osmesa = os.path.join(args.build, "tests", "llvmpipe", "fastshade_osmesa")
    for exe in (fastshade, osmesa):
        if not os.access(exe, os.X_OK):
            sys.exit(f"{exe} not found: build first (bash scripts/setup.sh)")
    ensure_models()
    tmp = os.path.join(args.build, "compare_llvmpipe")
    os.makedirs(tmp, exist_ok=True)
    cpu = subprocess.run(["sh", "-c", "grep -m1 'model name' /proc/cpuinfo | cut -d: -f2"],
                         capture_output=True, text=True).stdout.strip()
    print(f"# fastshade vs llvmpipe, {WIDTH}x{HEIGHT}, shininess {SHININESS}, {os.cpu_count()} CPUs ({cpu}), "
          f"{args.runs} alternating runs of {args.frames} frames each\n")
    print("| scene | mode | threads | fastshade ms | llvmpipe ms | speedup | PSNR dB | fastshade Mtri/s | fastshade Mpix/s |")
    print("|---|---|---|---|---|---|---|---|---|")
    results = []
    wanted = set(args.scenes.split(","))
    for scene, model_file in SCENES:
        if scene not in wanted:
            continue
        model = os.path.join(HERE, "models", model_file)
        for mode in args.modes.split(","):
            a_img, b_img = os.path.join(tmp, f"{scene}_{mode}_fastshade.ppm"), os.path.join(tmp, f"{scene}_{mode}_llvmpipe.ppm")
            # One sample a pixel, as the llvmpipe side draws (render's default is 4).
            subprocess.run([fastshade, "render", model, "-o", a_img, "--samples", "1"] + common_args(mode), check=True)
            subprocess.run([osmesa, model, "-o", b_img, "--threads", "2"] + common_args(mode), check=True)
            quality, worst = psnr(read_ppm(a_img), read_ppm(b_img))
            for threads in [int(t) for t in args.threads.split(",")]:
                row = {"scene": scene, "mode": mode, "threads": threads, "psnr_db": quality, "max_diff": worst}
                if quality < 40:
                    row["skipped"] = "images differ"
                    print(f"| {scene} | {mode} | {threads} | - | - | not timed: PSNR {quality:.1f} dB < 40 | | | |")
                    results.append(row)
                    continue
                a_ms, b_ms, a_last = [], [], None
                for _ in range(args.runs):
                    a_last = run_json([fastshade, "bench", model, "--json", "--frames", str(args.frames),
                                       "--warmup", "1", "--threads", str(threads)] + common_args(mode))
                    a_ms.append(a_last["median_ms"])
                    env = dict(os.environ, LP_NUM_THREADS=str(threads))
                    b = run_json([osmesa, model, "-o", os.path.join(tmp, "timing.ppm"), "--frames", str(args.frames),
                                  "--threads", str(threads)] + common_args(mode), env)
                    b_ms.append(b["median_ms"])
                a, b = statistics.median(a_ms), statistics.median(b_ms)
                mtri = a_last["triangles"] / (a * 1e3)
                mpix = a_last["pixels_shaded"] / (a * 1e3)
                row.update(fastshade_ms=a, llvmpipe_ms=b, speedup=b / a, fastshade_runs=a_ms, llvmpipe_runs=b_ms,
                           mtriangles_per_s=mtri, mpixels_per_s=mpix, simd_target=a_last["simd_target"])
                results.append(row)
                q = "inf" if math.isinf(quality) else f"{quality:.1f}"
                print(f"| {scene} | {mode} | {threads} | {a:.2f} | {b:.2f} | {b / a:.2f}x | {q} | {mtri:.1f} | {mpix:.0f} |",
                      flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1, default=str)


if __name__ == "__main__":
    main()
