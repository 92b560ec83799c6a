#!/usr/bin/env python3
"""Writes the glTF benchmark models of docs/PERFORMANCE.md ("Loading a model") into bench/models/:
  torus1m.glb           an indexed torus of 1,000,000 triangles (500 x 1000 quads): float
                        positions and normals interleaved, uint32 indices, one node
  torus1m_nonormals.glb the same without normals (the loader computes smooth ones)

  python3 bench/make_gltf.py [triangles]     (default 1000000; rounded to whole rings)
numpy writes the arrays when it is installed; plain Python takes a few seconds more.
"""
import json
import math
import os
import struct
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from make_obj import torus_grid  # noqa: E402  (the same grid as the OBJ and PLY tori)

out_dir = os.path.join(here, "models")


def torus(rings, segments, major=1.0, minor=0.35):
    """rings x segments quads, two triangles each; seam vertices shared (indexed)."""
    try:
        import numpy as np
    except ImportError:
        np = None
    if np is not None:
        u = (np.arange(rings) * (2 * math.pi / rings))[:, None]
        v = (np.arange(segments) * (2 * math.pi / segments))[None, :]
        cu, su, cv, sv = np.cos(u), np.sin(u), np.cos(v), np.sin(v)
        pos = np.stack([(major + minor * cv) * cu, minor * sv * np.ones_like(cu), (major + minor * cv) * su], -1)
        nrm = np.stack([cv * cu, sv * np.ones_like(cu), cv * su], -1)
        vertices = np.concatenate([pos, nrm], -1).astype("<f4").reshape(-1, 6)
        i = np.arange(rings)[:, None]
        j = np.arange(segments)[None, :]
        a = i * segments + j
        b = ((i + 1) % rings) * segments + j
        c = ((i + 1) % rings) * segments + (j + 1) % segments
        d = i * segments + (j + 1) % segments
        quads = np.stack([a, d, b, b, d, c], -1).astype("<u4").reshape(-1)
        return vertices.tobytes(), quads.tobytes(), pos.reshape(-1, 3)
    vertices, indices = bytearray(), bytearray()
    for i in range(rings):
        u = 2 * math.pi * i / rings
        for j in range(segments):
            v = 2 * math.pi * j / segments
            n = (math.cos(v) * math.cos(u), math.sin(v), math.cos(v) * math.sin(u))
            p = ((major + minor * math.cos(v)) * math.cos(u), minor * math.sin(v), (major + minor * math.cos(v)) * math.sin(u))
            vertices += struct.pack("<6f", *p, *n)
    for i in range(rings):
        for j in range(segments):
            a, b = i * segments + j, ((i + 1) % rings) * segments + j
            c, d = ((i + 1) % rings) * segments + (j + 1) % segments, i * segments + (j + 1) % segments
            indices += struct.pack("<6I", a, d, b, b, d, c)
    return bytes(vertices), bytes(indices), None


def write_glb(path, vertices, indices, vertex_count, normals):
    if not normals:  # keep the positions only: 12 of every 24 bytes
        vertices = b"".join(vertices[k:k + 12] for k in range(0, len(vertices), 24))
    stride = 24 if normals else 12
    attributes = {"POSITION": 0}
    accessors = [{"bufferView": 0, "componentType": 5126, "count": vertex_count, "type": "VEC3",
                  "min": [-1.35, -0.35, -1.35], "max": [1.35, 0.35, 1.35]}]
    if normals:
        attributes["NORMAL"] = 2
    accessors.append({"bufferView": 1, "componentType": 5125, "count": len(indices) // 4, "type": "SCALAR"})
    if normals:
        accessors.append({"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": vertex_count,
                          "type": "VEC3"})
    doc = {"asset": {"version": "2.0", "generator": "fastshade bench/make_gltf.py"}, "scene": 0,
           "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": [{"attributes": attributes, "indices": 1}]}],
           "buffers": [{"byteLength": len(vertices) + len(indices)}],
           "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(vertices), "byteStride": stride},
                           {"buffer": 0, "byteOffset": len(vertices), "byteLength": len(indices)}],
           "accessors": accessors}
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    binary = vertices + indices
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(js) + 8 + len(binary)))
        f.write(struct.pack("<I4s", len(js), b"JSON") + js)
        f.write(struct.pack("<I4s", len(binary), b"BIN\0"))
        f.write(vertices)
        f.write(indices)


def main():
    triangles = int(sys.argv[1]) if len(sys.argv) > 1 else 1000000
    rings, segments, name = torus_grid(triangles)
    os.makedirs(out_dir, exist_ok=True)
    vertices, indices, _ = torus(rings, segments)
    count = rings * segments
    write_glb(os.path.join(out_dir, name + ".glb"), vertices, indices, count, normals=True)
    write_glb(os.path.join(out_dir, name + "_nonormals.glb"), vertices, indices, count, normals=False)
    print("wrote %s{,_nonormals}.glb: %d triangles, %d vertices" % (os.path.join(out_dir, name), 2 * count, count))


if __name__ == "__main__":
    main()
