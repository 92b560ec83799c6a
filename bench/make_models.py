#!/usr/bin/env python3
"""Writes the benchmark models of docs/PERFORMANCE.md into bench/models/:
  bunny.obj       the Stanford bunny from the npm package `bunny` (needs node_modules/bunny,
                  installed by bench/compare_llvmpipe.py with `npm install bunny`)
  sphere100k.obj  UV sphere, 224 x 224 quads (~100k triangles), smooth normals
  sphere960.obj   UV sphere, 20 rings x 24 segments (960 triangles), smooth normals
"""
import json, math, os, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
out_dir = os.path.join(here, "models")


def write_obj(path, positions, normals, faces):
    with open(path, "w") as f:
        f.write("# written by bench/make_models.py\n")
        for p in positions:
            f.write("v %.6f %.6f %.6f\n" % tuple(p))
        for n in normals:
            f.write("vn %.6f %.6f %.6f\n" % tuple(n))
        for a, b, c in faces:
            if normals:
                f.write("f %d//%d %d//%d %d//%d\n" % (a + 1, a + 1, b + 1, b + 1, c + 1, c + 1))
            else:
                f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))


def uv_sphere(rings, segments):
    """Poles are single rows of triangles: 2*segments*(rings-1) triangles in all."""
    pos, nrm, faces = [], [], []
    for i in range(rings + 1):
        th = math.pi * i / rings
        for j in range(segments + 1):
            ph = 2 * math.pi * j / segments
            n = (math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph))
            pos.append(n)
            nrm.append(n)
    idx = lambda i, j: i * (segments + 1) + j
    for i in range(rings):
        for j in range(segments):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            if i != 0:
                faces.append((a, b, d))
            if i != rings - 1:
                faces.append((b, c, d))
    return pos, nrm, faces


def main():
    os.makedirs(out_dir, exist_ok=True)
    node_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "node_modules")
    data = subprocess.run(["node", "-e", "const b=require('bunny');process.stdout.write(JSON.stringify(b))"],
                          cwd=os.path.dirname(node_dir), check=True, capture_output=True, text=True).stdout
    bunny = json.loads(data)
    write_obj(os.path.join(out_dir, "bunny.obj"), bunny["positions"], [], [tuple(c) for c in bunny["cells"]])
    # 2*s*(r-1) triangles: 224 rings x 224 segments -> 99904; 21 x 24 -> 960.
    write_obj(os.path.join(out_dir, "sphere100k.obj"), *uv_sphere(224, 224))
    write_obj(os.path.join(out_dir, "sphere960.obj"), *uv_sphere(21, 24))
    print("wrote", out_dir)


if __name__ == "__main__":
    main()
