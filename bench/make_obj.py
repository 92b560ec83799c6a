#!/usr/bin/env python3
"""Writes the OBJ benchmark models of docs/PERFORMANCE.md ("Loading a model") into bench/models/:
  torus1m.obj          the torus of make_gltf.py (500 x 1000 quads, seam vertices shared) as
                       1,000,000 triangles: "v" and "f a b c" lines (the loader computes
                       smooth normals)
  torus1m_normals.obj  the same with a "vn" per vertex and "f a//a b//b c//c" faces
  torus1m_quads.obj    the same as 500,000 quads "f a b c d" (the loader splits them)

  python3 bench/make_obj.py [triangles]     (default 1000000; rounded to whole rings)
Coordinates with six decimals, as most exporters print them.
"""
import math
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
out_dir = os.path.join(here, "models")


def torus(rings, segments, major=1.0, minor=0.35):
    """Positions, normals and quads (a, d, c, b: the two triangles a d b and b d c of
    make_gltf.py) of a rings x segments torus."""
    pos, nrm, quads = [], [], []
    for i in range(rings):
        u = 2 * math.pi * i / rings
        for j in range(segments):
            v = 2 * math.pi * j / segments
            nrm.append((math.cos(v) * math.cos(u), math.sin(v), math.cos(v) * math.sin(u)))
            pos.append(((major + minor * math.cos(v)) * math.cos(u), minor * math.sin(v),
                        (major + minor * math.cos(v)) * math.sin(u)))
    for i in range(rings):
        for j in range(segments):
            a, b = i * segments + j, ((i + 1) % rings) * segments + j
            c, d = ((i + 1) % rings) * segments + (j + 1) % segments, i * segments + (j + 1) % segments
            quads.append((a + 1, d + 1, c + 1, b + 1))
    return pos, nrm, quads


def write(path, pos, nrm, faces):
    with open(path, "w") as f:
        f.write("# %s: a torus of %d faces (bench/make_obj.py)\n" % (os.path.basename(path), len(faces)))
        f.write("".join("v %.6f %.6f %.6f\n" % p for p in pos))
        if nrm is not None:
            f.write("".join("vn %.6f %.6f %.6f\n" % n for n in nrm))
            f.write("".join("f " + " ".join("%d//%d" % (k, k) for k in face) + "\n" for face in faces))
        else:
            f.write("".join("f " + " ".join("%d" % k for k in face) + "\n" for face in faces))


def torus_grid(triangles):
    """(rings, segments, file name stem) of the torus of about `triangles` triangles that
    make_obj.py, make_gltf.py and make_ply.py write: twice as many segments as rings."""
    rings = max(3, int(round(math.sqrt(triangles / 4))))
    segments = max(3, triangles // (2 * rings))
    name = "torus%dm" % (2 * rings * segments // 1000000) if triangles >= 1000000 else "torus%dk" % (triangles // 1000)
    return rings, segments, name


def main():
    triangles = int(sys.argv[1]) if len(sys.argv) > 1 else 1000000
    rings, segments, name = torus_grid(triangles)
    os.makedirs(out_dir, exist_ok=True)
    pos, nrm, quads = torus(rings, segments)
    tris = [t for a, d, c, b in quads for t in ((a, d, b), (b, d, c))]
    base = os.path.join(out_dir, name)
    write(base + ".obj", pos, None, tris)
    write(base + "_normals.obj", pos, nrm, tris)
    write(base + "_quads.obj", pos, None, quads)
    print("wrote %s{,_normals,_quads}.obj: %d triangles, %d vertices" % (base, len(tris), len(pos)))


if __name__ == "__main__":
    main()
