#!/usr/bin/env python3
"""Writes the glTF 2.0 models that tests/test_gltf_reader.cc reads, into tests/data/models/gltf/.

Run from anywhere: python3 tests/data/models/make_gltf_models.py
Each file exercises a part of the glTF reader (src/io/gltf_mesh.cc) that the models of
make_models.py do not: node hierarchies (matrix, rotation, several scenes, instancing,
mirroring), every primitive mode and index type, byteStride, sparse accessors,
KHR_mesh_quantization, KHR_draco_mesh_compression, and vertices to weld. All buffers are embedded (GLB BIN chunk or
base64 data URI), so each file is also a self-contained fuzz seed. Deterministic: the
same bytes on every run.

tests/data/bad/assimp_gltf_overflow.gltf is not written here: it is the file of the
hostile-inputs issue, checked in as it was given (assimp 5.2.5 reads past a heap buffer
on it).
"""

import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "gltf")

FLOAT, BYTE, UBYTE, SHORT, USHORT, UINT = 5126, 5120, 5121, 5122, 5123, 5125
PACK = {FLOAT: "f", BYTE: "b", UBYTE: "B", SHORT: "h", USHORT: "H", UINT: "I"}
POINTS, LINES, TRIANGLES, STRIP, FAN = 0, 1, 4, 5, 6


class Builder:
    """Collects binary data into one buffer and the JSON objects that describe it."""

    def __init__(self):
        self.data = b""
        self.doc = {"asset": {"version": "2.0", "generator": "fastshade make_gltf_models.py"},
                    "buffers": [], "bufferViews": [], "accessors": [], "meshes": [], "nodes": [], "scenes": []}

    def view(self, raw, stride=None):
        self.data += b"\0" * (-len(self.data) % 4)
        v = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(raw)}
        if stride:
            v["byteStride"] = stride
        self.data += raw
        self.doc["bufferViews"].append(v)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, values, ctype, type_, view=None, offset=0, normalized=False, count=None, **extra):
        """values: a list of tuples (or scalars); packed tightly into a new view unless `view` is given."""
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[type_]
        flat = [c for v in values for c in (v if isinstance(v, tuple) else (v,))]
        if view is None and values:
            view = self.view(struct.pack("<%d%s" % (len(flat), PACK[ctype]), *flat))
        a = {"componentType": ctype, "type": type_, "count": count if count is not None else len(flat) // n}
        if view is not None:
            a["bufferView"] = view
        if offset:
            a["byteOffset"] = offset
        if normalized:
            a["normalized"] = True
        if ctype == FLOAT and values and type_ == "VEC3":
            a["min"] = [min(v[k] for v in values) for k in range(3)]
            a["max"] = [max(v[k] for v in values) for k in range(3)]
        a.update(extra)
        self.doc["accessors"].append(a)
        return len(self.doc["accessors"]) - 1

    def mesh(self, primitives):
        self.doc["meshes"].append({"primitives": primitives})
        return len(self.doc["meshes"]) - 1

    def node(self, **fields):
        self.doc["nodes"].append(fields)
        return len(self.doc["nodes"]) - 1

    def gltf(self):
        doc = dict(self.doc)
        doc["buffers"] = [{"byteLength": len(self.data),
                           "uri": "data:application/octet-stream;base64," + base64.b64encode(self.data).decode()}]
        return (json.dumps(doc, indent=1) + "\n").encode()

    def glb(self):
        doc = dict(self.doc)
        doc["buffers"] = [{"byteLength": len(self.data)}]
        js = json.dumps(doc, separators=(",", ":")).encode()
        js += b" " * (-len(js) % 4)
        binary = self.data + b"\0" * (-len(self.data) % 4)
        body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(binary), b"BIN\0") + binary
        return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def flat_cube():
    """24 vertices (a flat normal per face), 36 indices; one -0 coordinate per corner group."""
    corners = [(x, y, z) for z in (-0.5, 0.5) for y in (-0.5, 0.5) for x in (-0.5, 0.5)]
    quads = [((0, 2, 3, 1), (0.0, 0.0, -1.0)), ((4, 5, 7, 6), (0.0, 0.0, 1.0)), ((0, 1, 5, 4), (0.0, -1.0, 0.0)),
             ((2, 6, 7, 3), (0.0, 1.0, 0.0)), ((0, 4, 6, 2), (-1.0, 0.0, 0.0)), ((1, 3, 7, 5), (1.0, 0.0, 0.0))]
    pos, nrm, idx = [], [], []
    for q, n in quads:
        base = len(pos)
        for i in q:
            pos.append(corners[i])
            # -0 in the normals: the weld counts it as +0, the bits are the first corner's.
            nrm.append(tuple(-0.0 if c == 0 and (i % 2) else c for c in n))
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    return pos, nrm, idx


def nodes_glb():
    """Two scenes ("scene": 1 is the default) with two root nodes, matrix and TRS nodes, a
    mesh instanced three times (once mirrored), interleaved POSITION/NORMAL (byteStride 24)
    and uint32 indices; a tetrahedron without normals and with uint16 indices."""
    b = Builder()
    pos, nrm, idx = flat_cube()
    interleaved = b"".join(struct.pack("<6f", *p, *n) for p, n in zip(pos, nrm))
    view = b.view(interleaved, stride=24)
    p_acc = b.accessor(pos, FLOAT, "VEC3", view=view, count=len(pos))
    b.doc["accessors"][p_acc].update(min=[-0.5] * 3, max=[0.5] * 3)
    n_acc = b.accessor([], FLOAT, "VEC3", view=view, offset=12, count=len(nrm))
    i_acc = b.accessor(idx, UINT, "SCALAR")
    cube = b.mesh([{"attributes": {"POSITION": p_acc, "NORMAL": n_acc}, "indices": i_acc}])
    tet_pos = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
    tet_idx = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
    tet = b.mesh([{"attributes": {"POSITION": b.accessor(tet_pos, FLOAT, "VEC3")},
                   "indices": b.accessor(tet_idx, USHORT, "SCALAR")}])
    # A rotation of 0.7 rad about a skewed axis (unit quaternion, x y z w), a shear matrix.
    axis = (0.3, 0.8, -0.52)
    length = math.sqrt(sum(c * c for c in axis))
    s, c = math.sin(0.35), math.cos(0.35)
    q = [a / length * s for a in axis] + [c]
    matrix = [1, 0, 0, 0, 0.25, 1, 0, 0, 0, 0, 1.5, 0, 0.125, -2, 3, 1]  # column-major
    b.node(name="decoy", mesh=cube)                                                    # 0: scene 0 only
    b.node(name="rotated", mesh=cube, translation=[1, 2, 3], rotation=q, scale=[0.5, 2, 1],
           children=[2, 3])                                                            # 1
    b.node(name="sheared", mesh=cube, matrix=matrix)                                   # 2
    b.node(name="mirrored", mesh=cube, scale=[-1, 1, 1], translation=[-4, 0, 0])       # 3
    b.node(name="tetra", mesh=tet, translation=[0, -3, 0], children=[5])               # 4
    b.node(name="tetra child", mesh=tet, rotation=[0, 0, 0.6, 0.8])                    # 5
    b.doc["scenes"] = [{"nodes": [0]}, {"nodes": [1, 4]}]
    b.doc["scene"] = 1
    return b.glb()


def modes_gltf():
    """Every triangle mode with and without indices, points and lines beside them, a
    triangle with an index out of range, and a TRIANGLES count that is no multiple of 3."""
    b = Builder()
    strip = [(0.5 * (i // 2), 0.25 * (i % 2) + 0.1 * i * i / 8, 0.0) for i in range(8)]
    strip_n = [(0.0, 0.0, 1.0)] * 8
    fan = [(0.0, 0.0, 1.0)] + [(math.cos(a), math.sin(a), 1.0 + 0.1 * a) for a in (0, 0.8, 1.7, 2.5, 3.3)]
    tris = [(0.0, 0.0, 2.0), (1.0, 0.0, 2.0), (0.0, 1.0, 2.0), (1.0, 1.0, 2.1), (2.0, 1.0, 2.0)]
    loose = [(0.0, -1.0 - 0.1 * k, 3.0 + (k % 3) * 0.3) for k in range(7)]
    prims = [
        {"attributes": {"POSITION": b.accessor(strip, FLOAT, "VEC3"), "NORMAL": b.accessor(strip_n, FLOAT, "VEC3")},
         "indices": b.accessor([0, 1, 2, 3, 4, 5, 6, 7], UBYTE, "SCALAR"), "mode": STRIP},
        {"attributes": {"POSITION": b.accessor(strip[:5], FLOAT, "VEC3")}, "mode": STRIP},
        {"attributes": {"POSITION": b.accessor(fan, FLOAT, "VEC3")}, "mode": FAN},
        {"attributes": {"POSITION": b.accessor(fan, FLOAT, "VEC3")},
         "indices": b.accessor([0, 5, 4, 3, 2, 1], USHORT, "SCALAR"), "mode": FAN},
        # The second triangle names vertex 9 of 5: glTF2Importer drops it, and so does the reader.
        {"attributes": {"POSITION": b.accessor(tris, FLOAT, "VEC3")},
         "indices": b.accessor([0, 1, 2, 1, 9, 2, 1, 3, 2, 3, 4, 2], USHORT, "SCALAR")},
        {"attributes": {"POSITION": b.accessor(loose, FLOAT, "VEC3")}},  # 7 vertices: 2 triangles
        {"attributes": {"POSITION": b.accessor(loose, FLOAT, "VEC3")}, "mode": LINES},
        {"attributes": {"POSITION": b.accessor(loose, FLOAT, "VEC3")}, "mode": POINTS},
    ]
    b.node(mesh=b.mesh(prims))
    b.doc["scenes"] = [{"nodes": [0]}]
    return b.gltf()


def sparse_gltf(index_type):
    """Sparse accessors: positions over a base bufferView with three replaced, and
    positions without a bufferView (zeros) with every vertex given by the sparse values."""
    b = Builder()
    grid = [(0.5 * (i % 3), 0.5 * (i // 3), 0.0) for i in range(9)]
    grid_idx = [0, 1, 3, 1, 4, 3, 1, 2, 4, 2, 5, 4, 3, 4, 6, 4, 7, 6, 4, 5, 7, 5, 8, 7]
    targets, values = [1, 4, 8], [(0.5, 0.0, 0.25), (0.5, 0.5, 0.5), (1.0, 1.0, -0.25)]
    fmt = PACK[index_type]
    sparse = {"count": 3,
              "indices": {"bufferView": b.view(struct.pack("<3" + fmt, *targets)), "componentType": index_type},
              "values": {"bufferView": b.view(b"".join(struct.pack("<3f", *v) for v in values))}}
    base = b.view(b"".join(struct.pack("<3f", *p) for p in grid))
    patched = b.accessor([], FLOAT, "VEC3", view=base, count=9, sparse=sparse,
                         min=[0.0, 0.0, -0.25], max=[1.0, 1.0, 0.5])
    tri = [(2.0, 0.0, 0.0), (3.0, 0.0, 0.0), (2.0, 1.0, 0.5), (3.0, 1.0, 0.0)]
    all_sparse = {"count": 4,
                  "indices": {"bufferView": b.view(struct.pack("<4" + fmt, 0, 1, 2, 3)), "componentType": index_type},
                  "values": {"bufferView": b.view(b"".join(struct.pack("<3f", *v) for v in tri))}}
    zeros = b.accessor([], FLOAT, "VEC3", count=4, sparse=all_sparse, min=[2.0, 0.0, 0.0], max=[3.0, 1.0, 0.5])
    b.node(mesh=b.mesh([{"attributes": {"POSITION": patched}, "indices": b.accessor(grid_idx, UBYTE, "SCALAR")},
                        {"attributes": {"POSITION": zeros}, "indices": b.accessor([0, 1, 2, 2, 1, 3], UBYTE, "SCALAR")}]))
    b.doc["scenes"] = [{"nodes": [0]}]
    b.doc["scene"] = 0
    return b.gltf()


def quantized_gltf():
    """KHR_mesh_quantization: normalized short positions under a node that scales them
    back, normalized byte normals; unsigned short positions as plain integers; byte
    positions, normalized (-128 clamps to -1)."""
    b = Builder()
    q_pos = [(-32767, -32767, 0), (32767, -32767, 0), (-32767, 32767, 0), (32767, 32767, 16384)]
    q_nrm = [(0, 0, 127), (0, 0, 127), (0, -127, 0), (90, 0, 90)]
    u_pos = [(0, 0, 5), (4, 0, 5), (0, 3, 5)]
    b_pos = [(-128, 0, 0), (127, 0, 0), (0, 127, 64)]
    prims = [
        {"attributes": {"POSITION": b.accessor(q_pos, SHORT, "VEC3", normalized=True),
                        "NORMAL": b.accessor(q_nrm, BYTE, "VEC3", normalized=True)},
         "indices": b.accessor([0, 1, 2, 2, 1, 3], UBYTE, "SCALAR")},
        {"attributes": {"POSITION": b.accessor(u_pos, USHORT, "VEC3")}},
        {"attributes": {"POSITION": b.accessor(b_pos, BYTE, "VEC3", normalized=True)}},
    ]
    b.node(mesh=b.mesh(prims), scale=[2, 2, 2])
    b.doc["scenes"] = [{"nodes": [0]}]
    b.doc["extensionsUsed"] = ["KHR_mesh_quantization"]
    b.doc["extensionsRequired"] = ["KHR_mesh_quantization"]
    return b.gltf()


def weld_glb():
    """What the weld decides: vertices repeated at other indices (same position and
    normal, or -0 for +0), vertices no triangle uses, a zero normal (that primitive's
    normals are computed instead) and two primitives of one mesh sharing its accessors."""
    b = Builder()
    pos = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0), (-0.0, 1.0, 0.0),
           (1.0, 1.0, 0.0), (7.0, 7.0, 7.0), (0.0, 0.0, 0.0)]
    nrm = [(0.0, 0.0, 1.0)] * 5 + [(0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.0, 0.0, 2.0)]
    p_acc, n_acc = b.accessor(pos, FLOAT, "VEC3"), b.accessor(nrm, FLOAT, "VEC3")
    zero_n = b.accessor([(0.0, 0.0, 1.0), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)], FLOAT, "VEC3")
    prims = [
        {"attributes": {"POSITION": p_acc, "NORMAL": n_acc}, "indices": b.accessor([0, 1, 2, 3, 5, 4], UBYTE, "SCALAR")},
        {"attributes": {"POSITION": p_acc, "NORMAL": n_acc}, "indices": b.accessor([7, 3, 4], UBYTE, "SCALAR")},
        {"attributes": {"POSITION": b.accessor([(0.0, 0.0, 1.0), (1.0, 0.0, 1.0), (0.0, 1.0, 1.0)], FLOAT, "VEC3"),
                        "NORMAL": zero_n}},
    ]
    b.node(mesh=b.mesh(prims))
    b.doc["scenes"] = [{"nodes": [0]}]
    return b.glb()


# An octahedron (8 triangles, 6 points, positions of +-0.5 and their normals), draco
# encoded with libdraco 1.5.5 (positions quantized to 14 bits, normals to 10), its
# attributes' unique ids 0 (POSITION) and 1 (NORMAL). Python has no draco encoder, so the
# bytes are kept here as they came out.
DRACO_OCTAHEDRON = base64.b64decode(
    "RFJBQ08CAgEBAAAABggBBwAAAm8VAQEQ/wLMQAL/AAAAAAABAAkDAAACAQEJAwABAwEBAQAPNwFAAQD///8PAAAA"
    "/////////wDA////AwAAwP/f//f/AMD/DwAAAAD/PwAAAAAAvwAAAL8AAAC/AACAPw4AAwEACyOtKlUVA9VaigAA"
    "+P+///8B+P8fwH8A/wMAAP8BAAAK")


def draco_gltf():
    """KHR_draco_mesh_compression: the primitive's accessors have no bufferView, the data is
    the draco mesh's; two instances, the second turned and moved."""
    b = Builder()
    view = b.view(DRACO_OCTAHEDRON)
    position = b.accessor([], FLOAT, "VEC3", count=6, min=[-0.5] * 3, max=[0.5] * 3)
    normal = b.accessor([], FLOAT, "VEC3", count=6)
    indices = b.accessor([], USHORT, "SCALAR", count=24)
    draco = {"bufferView": view, "attributes": {"POSITION": 0, "NORMAL": 1}}
    mesh = b.mesh([{"attributes": {"POSITION": position, "NORMAL": normal}, "indices": indices,
                    "extensions": {"KHR_draco_mesh_compression": draco}}])
    b.node(mesh=mesh)
    b.node(mesh=mesh, translation=[2, 0, 0], rotation=[0, 0.6, 0, 0.8])
    b.doc["scenes"] = [{"nodes": [0, 1]}]
    b.doc["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    b.doc["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    return b.gltf()


def write(name, data):
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(data)


def main():
    os.makedirs(OUT, exist_ok=True)
    write("nodes.glb", nodes_glb())
    write("modes.gltf", modes_gltf())
    write("sparse.gltf", sparse_gltf(USHORT))
    write("sparse_u8.gltf", sparse_gltf(UBYTE))
    write("sparse_u32.gltf", sparse_gltf(UINT))
    write("quantized.gltf", quantized_gltf())
    write("weld.glb", weld_glb())
    write("draco.gltf", draco_gltf())


if __name__ == "__main__":
    main()
