#!/usr/bin/env python3
"""Writes the PLY benchmark models of docs/PERFORMANCE.md ("Loading a model") into bench/models/:
  torus1m_binary.ply  the torus of make_obj.py / make_gltf.py (500 x 1000 quads, seam
                      vertices shared) as 1,000,000 triangles, binary little endian:
                      float x y z per vertex, uchar-counted int lists per face (19 MB)
  torus1m_ascii.ply   the same as ASCII, six decimals (the loader computes smooth normals)

  python3 bench/make_ply.py [triangles]     (default 1000000; rounded to whole rings)
"""
import os
import struct
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from make_obj import torus, torus_grid  # noqa: E402

out_dir = os.path.join(here, "models")


def header(fmt, vertices, faces):
    return ("ply\nformat %s 1.0\ncomment written by bench/make_ply.py\nelement vertex %d\n"
            "property float x\nproperty float y\nproperty float z\nelement face %d\n"
            "property list uchar int vertex_indices\nend_header\n" % (fmt, vertices, faces)).encode()


def main():
    triangles = int(sys.argv[1]) if len(sys.argv) > 1 else 1000000
    rings, segments, _ = torus_grid(triangles)
    pos, _, quads = torus(rings, segments)
    tris = []
    for a, d, c, b in quads:  # 1-based, as make_obj.py writes them
        tris.append((a - 1, d - 1, b - 1))
        tris.append((b - 1, d - 1, c - 1))
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "torus1m_binary.ply")
    with open(path, "wb") as f:
        f.write(header("binary_little_endian", len(pos), len(tris)))
        f.write(b"".join(struct.pack("<3f", *p) for p in pos))
        f.write(b"".join(struct.pack("<B3i", 3, *t) for t in tris))
    print(path, len(tris), "triangles")
    path = os.path.join(out_dir, "torus1m_ascii.ply")
    with open(path, "w") as f:
        f.write(header("ascii", len(pos), len(tris)).decode())
        f.writelines("%.6f %.6f %.6f\n" % p for p in pos)
        f.writelines("3 %d %d %d\n" % t for t in tris)
    print(path, len(tris), "triangles")


if __name__ == "__main__":
    main()
