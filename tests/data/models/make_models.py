#!/usr/bin/env python3
"""Writes the small model files that tests/test_loaders.cc reads.

Run from anywhere: python3 tests/data/models/make_models.py
Good models go to tests/data/models/, malformed ones to tests/data/bad/. Everything is
deterministic (fixed seed for the garbage file) so regenerating gives identical bytes.
"""

import base64
import json
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
BAD = os.path.join(os.path.dirname(HERE), "bad")

# Unit cube [-0.5, 0.5]^3: 8 corners and 6 counter-clockwise quads (seen from outside).
CUBE_V = [(x, y, z) for z in (-0.5, 0.5) for y in (-0.5, 0.5) for x in (-0.5, 0.5)]
# index = x + 2y + 4z (bits)
CUBE_QUADS = [
    ((0, 2, 3, 1), (0, 0, -1)),  # -z
    ((4, 5, 7, 6), (0, 0, 1)),   # +z
    ((0, 1, 5, 4), (0, -1, 0)),  # -y
    ((2, 6, 7, 3), (0, 1, 0)),   # +y
    ((0, 4, 6, 2), (-1, 0, 0)),  # -x
    ((1, 3, 7, 5), (1, 0, 0)),   # +x
]


def cube_tris():
    """12 triangles (index triples) and their face normals."""
    tris, normals = [], []
    for (a, b, c, d), n in CUBE_QUADS:
        tris += [(a, b, c), (a, c, d)]
        normals += [n, n]
    return tris, normals


def write(path, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(path, mode) as f:
        f.write(data)


def fmt(v):
    return " ".join("%g" % c for c in v)


def cube_obj():
    lines = ["# unit cube with per-face normals", "o cube"]
    lines += ["v " + fmt(v) for v in CUBE_V]
    lines += ["vn " + fmt(n) for _, n in CUBE_QUADS]
    for i, (q, _) in enumerate(CUBE_QUADS):
        # Quads on purpose: the loader must triangulate.
        lines.append("f " + " ".join("%d//%d" % (v + 1, i + 1) for v in q))
    return "\n".join(lines) + "\n"


TETRA_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def tetra_obj():
    lines = ["# tetrahedron without normals", "o tetra"]
    lines += ["v " + fmt(v) for v in TETRA_V]
    lines += ["f %d %d %d" % tuple(i + 1 for i in f) for f in TETRA_F]
    return "\n".join(lines) + "\n"


def multi_group_obj():
    # Object "quad": a unit square in z = 0 (2 triangles); object "tetra": the tetrahedron
    # moved by +3 in x (4 triangles). Global vertex numbering as OBJ requires.
    lines = ["# two objects", "o quad", "v 0 0 0", "v 1 0 0", "v 1 1 0", "v 0 1 0",
             "f 1 2 3 4", "o tetra", "g tetra_group"]
    lines += ["v " + fmt((x + 3, y, z)) for x, y, z in TETRA_V]
    lines += ["f %d %d %d" % tuple(i + 5 for i in f) for f in TETRA_F]
    return "\n".join(lines) + "\n"


def ply_header(fmt_name, normals):
    h = ["ply", "format %s 1.0" % fmt_name, "comment unit cube", "element vertex 8",
         "property float x", "property float y", "property float z"]
    if normals:
        h += ["property float nx", "property float ny", "property float nz"]
    h += ["element face 6", "property list uchar int vertex_indices", "end_header"]
    return "\n".join(h) + "\n"


def corner_normal(v):
    s = 3 ** -0.5
    return tuple(s if c > 0 else -s for c in v)


def cube_ascii_ply():
    # No normals: the loader computes smooth ones.
    out = ply_header("ascii", False)
    out += "".join(fmt(v) + "\n" for v in CUBE_V)
    out += "".join("4 " + " ".join(map(str, q)) + "\n" for q, _ in CUBE_QUADS)
    return out


def cube_binary_ply():
    # With per-vertex normals (the corner diagonals), little-endian.
    out = ply_header("binary_little_endian", True).encode()
    for v in CUBE_V:
        out += struct.pack("<6f", *v, *corner_normal(v))
    for q, _ in CUBE_QUADS:
        out += struct.pack("<B4i", 4, *q)
    return out


def cube_ascii_stl():
    tris, normals = cube_tris()
    out = ["solid cube"]
    for t, n in zip(tris, normals):
        out.append("  facet normal " + fmt(n))
        out.append("    outer loop")
        out += ["      vertex " + fmt(CUBE_V[i]) for i in t]
        out.append("    endloop")
        out.append("  endfacet")
    out.append("endsolid cube")
    return "\n".join(out) + "\n"


def binary_stl(tris, count=None, zero_normals=True):
    header = b"fastshade test cube, binary".ljust(80, b" ")
    out = header + struct.pack("<I", len(tris) if count is None else count)
    for p0, p1, p2 in tris:
        # Many exporters write zero facet normals; the loader must compute its own then.
        n = (0.0, 0.0, 0.0)
        out += struct.pack("<3f", *n) + struct.pack("<9f", *p0, *p1, *p2) + b"\0\0"
    return out


def cube_position_tris():
    tris, _ = cube_tris()
    return [tuple(CUBE_V[i] for i in t) for t in tris]


def gltf_scene(normals=True):
    """The glTF JSON (without buffer uri) and the binary buffer.

    Node "parent" (translation (0,1,0), scale 2) holds a cube mesh and has a child node
    "child" (translation (3,0,0)) holding the same cube. World bounds: parent cube
    x,z in [-1,1], y in [0,2]; child cube x in [5,7], y in [0,2], z in [-1,1].
    The cube has 24 vertices (flat normals per face) and ushort indices.
    """
    pos, nrm, idx = [], [], []
    for q, n in CUBE_QUADS:
        base = len(pos)
        for i in q:
            pos.append(CUBE_V[i])
            nrm.append(n)
        idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    pos_b = b"".join(struct.pack("<3f", *p) for p in pos)
    nrm_b = b"".join(struct.pack("<3f", *n) for n in nrm)
    idx_b = struct.pack("<%dH" % len(idx), *idx)
    idx_b += b"\0" * (-len(idx_b) % 4)
    if not normals:
        nrm_b = b""
    buf = pos_b + nrm_b + idx_b
    attributes = {"POSITION": 0, "NORMAL": 1} if normals else {"POSITION": 0}
    doc = {
        "asset": {"version": "2.0", "generator": "fastshade make_models.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "parent", "mesh": 0, "translation": [0, 1, 0], "scale": [2, 2, 2],
             "children": [1]},
            {"name": "child", "mesh": 0, "translation": [3, 0, 0]},
        ],
        "meshes": [{"name": "cube", "primitives": [
            {"attributes": attributes, "indices": 2, "mode": 4}]}],
        "buffers": [{"byteLength": len(buf)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(pos_b), "target": 34962},
            {"buffer": 0, "byteOffset": len(pos_b), "byteLength": len(nrm_b), "target": 34962},
            {"buffer": 0, "byteOffset": len(pos_b) + len(nrm_b), "byteLength": len(idx) * 2,
             "target": 34963},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(pos), "type": "VEC3",
             "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5]},
            {"bufferView": 1, "componentType": 5126, "count": len(nrm), "type": "VEC3"},
            {"bufferView": 2, "componentType": 5123, "count": len(idx), "type": "SCALAR"},
        ],
    }
    return doc, buf


def scene_gltf():
    doc, buf = gltf_scene()
    doc["buffers"][0]["uri"] = ("data:application/octet-stream;base64," +
                                base64.b64encode(buf).decode())
    return json.dumps(doc, indent=1) + "\n"


def scene_glb():
    # Without normals, so the glTF path through ComputeSmoothNormals is covered too.
    doc, buf = gltf_scene(normals=False)
    js = json.dumps(doc, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    buf += b"\0" * (-len(buf) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(buf), b"BIN\0") + buf
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def scene_external():
    """The same scene with its buffer in a separate .bin file next to the .gltf."""
    doc, buf = gltf_scene()
    doc["buffers"][0]["uri"] = "scene_external.bin"
    return json.dumps(doc, indent=1) + "\n", buf


def mirrored_gltf():
    """One counter-clockwise triangle (normal +z) under a node with scale (-1, 1, 1).

    The mirror reverses the winding, so the loader has to swap two corners to keep the
    triangle front-facing with its (transformed) normal.
    """
    pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    nrm = struct.pack("<9f", 0, 0, 1, 0, 0, 1, 0, 0, 1)
    buf = pos + nrm
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "mirror", "mesh": 0, "scale": [-1, 1, 1]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}],
        "buffers": [{"byteLength": len(buf), "uri": "data:application/octet-stream;base64," +
                     base64.b64encode(buf).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 36}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
        ],
    }
    return json.dumps(doc, indent=1) + "\n"


def main():
    os.makedirs(BAD, exist_ok=True)
    m = lambda name: os.path.join(HERE, name)
    b = lambda name: os.path.join(BAD, name)

    write(m("cube.obj"), cube_obj())
    write(m("tetra_nonormals.obj"), tetra_obj())
    write(m("multi_group.obj"), multi_group_obj())
    write(m("cube_ascii.ply"), cube_ascii_ply())
    write(m("cube_binary.ply"), cube_binary_ply())
    # Blender 2.47's exporter wrote its banner without "comment"; assimp skips header
    # lines it does not know, and so does the precheck.
    blender = cube_ascii_ply().replace("format ascii 1.0\n", "format ascii 1.0\n"
                                       "Created by Blender3D 247 - www.blender.org, source file: \n")
    write(m("blender247_header.ply"), blender)
    write(m("cube_ascii.stl"), cube_ascii_stl())
    write(m("cube_binary.stl"), binary_stl(cube_position_tris()))
    write(m("scene.gltf"), scene_gltf())
    write(m("scene.glb"), scene_glb())
    ext_json, ext_bin = scene_external()
    write(m("scene_external.gltf"), ext_json)
    write(m("scene_external.bin"), ext_bin)
    write(m("mirrored.gltf"), mirrored_gltf())
    # Lines and points next to the triangles: the loader drops them.
    write(m("mixed_primitives.obj"), tetra_obj() + "l 1 2 3\np 4\n")

    # Malformed files.
    full = binary_stl(cube_position_tris())
    write(b("truncated_binary.stl"), full[:84 + 50 * 5 + 17])  # claims 12, holds 5.3
    ply = cube_binary_ply()
    write(b("truncated.ply"), ply[:len(ply) - 40])  # cut inside the face list
    rng = random.Random(1234)
    write(b("garbage.obj"), bytes(rng.randrange(256) for _ in range(2048)))
    write(b("out_of_range.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n")
    write(b("nan.obj"), "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
    write(b("empty.obj"), "# vertices but no faces\nv 0 0 0\nv 1 0 0\nv 0 1 0\n")
    # A file cut in the middle of a face line ("f 1 2" with no newline).
    write(b("truncated.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4")
    write(b("huge_claim.ply"),
          "ply\nformat ascii 1.0\nelement vertex 1000000000\n"
          "property float x\nproperty float y\nproperty float z\n"
          "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
          "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    write(b("huge_claim.stl"), binary_stl(cube_position_tris()[:2], count=10 ** 9))
    write(b("model.xyz"), tetra_obj())
    # "solid" followed by words that are no STL keywords, properly closed: assimp reads it
    # as an empty mesh.
    words = ["alpha", "beta", "gamma", "delta", "1.5", "-3", "loop"]
    text = " ".join(rng.choice(words) for _ in range(200))
    write(b("garbage.stl"), "solid junk\n" + text + "\nendsolid junk\n")
    stl = cube_ascii_stl()
    write(b("truncated_ascii.stl"), stl[:stl.index("facet", 600)])  # cut between facets
    # A coordinate missing, and one that is no number: assimp's number parser threw (and
    # its STL reader leaked); the loader's own check names the line (docs/ROBUSTNESS.md).
    facet = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0{}\nvertex 0 1 0\n"
    facet += "endloop\nendfacet\nendsolid t\n"
    write(b("missing_number_ascii.stl"), facet.format(""))
    write(b("not_a_number_ascii.stl"), facet.format(" abc"))
    write(b("not_a_number_ascii.ply"),
          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
          "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
          "end_header\n0 0 0\n1 abc 0\n0 1 0\n3 0 1 2\n")
    ply = cube_ascii_ply()
    write(b("truncated_ascii.ply"), ply[:ply.index("4 ", ply.index("end_header")) + 5])
    doc, _ = gltf_scene()
    doc["buffers"][0]["uri"] = "missing.bin"
    write(b("missing_buffer.gltf"), json.dumps(doc, indent=1) + "\n")
    write(b("lines_only.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3 1\np 2\n")
    glb = scene_glb()
    write(b("truncated.glb"), glb[:700])
    gltf = scene_gltf()
    write(b("truncated.gltf"), gltf[:700])
    huge_claims(b)
    fuzz_regressions(b)


def fuzz_regressions(b):
    """Inputs that crashed a fuzz target (docs/ROBUSTNESS.md), reduced by hand."""
    # A face with a list length of 0: assimp's post-processing aborted the process.
    write(b("zero_index_face.ply"),
          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
          "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
          "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n")
    # polygon_98k.ply (copied from the hostile-inputs issue, not written here) is a fuzzed
    # Blender cube whose last face claims 98,120 corners; its vertex lines are mangled
    # too. The same claim in a file whose lines are whole, so that the per-face limit is
    # what refuses it; the face's values are not there (the limit is checked first).
    header = ("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
              "property float z\nelement face 3\nproperty list uchar uint vertex_indices\n"
              "end_header\n")
    corners = "".join("%d %d %d\n" % (i & 1, (i >> 1) & 1, i >> 2) for i in range(8))
    write(b("polygon_98k_lines.ply"), header + corners + "4 0 1 3 2\n4 4 5 7 6\n98120 0 4 5\n")
    # An element split over two lines: assimp reads one element per line (and takes the
    # values a line lacks as zeros), so this is refused, not misread.
    write(b("split_element.ply"), header + corners.replace("1 1 1\n", "1 1\n1\n") +
          "4 0 1 3 2\n4 4 5 7 6\n3 0 4 5\n")


def huge_claims(b):
    """Files that claim 10^9 elements (or a 12 GB buffer) and hold a triangle's worth:
    refused from the header without allocating for the claim (tests/test_robustness.cc)."""
    write(b("huge_claim_binary.ply"),
          b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
          b"property float x\nproperty float y\nproperty float z\n"
          b"element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
          struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<B3i", 3, 0, 1, 2))
    pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    def doc(count, length):
        return {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
                "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
                "buffers": [{"byteLength": length}],
                "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": length}],
                "accessors": [{"bufferView": 0, "componentType": 5126, "count": count,
                               "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}]}
    uri = "data:application/octet-stream;base64," + base64.b64encode(pos).decode()
    claim = doc(10 ** 9, len(pos))
    claim["buffers"][0]["uri"] = uri
    write(b("huge_claim.gltf"), json.dumps(claim) + "\n")
    claim = doc(3, 12 * 10 ** 9)
    claim["buffers"][0]["uri"] = uri
    write(b("huge_claim_buffer.gltf"), json.dumps(claim) + "\n")
    js = json.dumps(doc(10 ** 9, 12 * 10 ** 9), separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(pos), b"BIN\0") + pos
    write(b("huge_claim.glb"), struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


if __name__ == "__main__":
    main()
