#!/usr/bin/env python3
"""Writes the small models of formats without a reader of fastshade's own (assimp reads
them) and of what real exporters write, that tests/test_formats.cc reads.

Run from anywhere: python3 tests/data/models/make_other_formats.py
Files go to tests/data/models/other/. Deterministic: regenerating gives identical bytes.
"""

import base64
import json
import os
import struct

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "other")

# Unit cube [-0.5, 0.5]^3, index = x + 2y + 4z; counter-clockwise quads seen from outside.
CUBE_V = [(x, y, z) for z in (-0.5, 0.5) for y in (-0.5, 0.5) for x in (-0.5, 0.5)]
CUBE_QUADS = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
CUBE_TRIS = [t for q in CUBE_QUADS for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]


def write(name, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(HERE, name), mode, **({} if mode == "wb" else {"newline": "\n"})) as f:
        f.write(data)


def off_cube():
    lines = ["OFF", f"{len(CUBE_V)} {len(CUBE_QUADS)} 0"]
    lines += [f"{x} {y} {z}" for x, y, z in CUBE_V]
    lines += ["4 " + " ".join(map(str, q)) for q in CUBE_QUADS]
    return "\n".join(lines) + "\n"


def chunk(cid, payload):
    return struct.pack("<HI", cid, 6 + len(payload)) + payload


def cube_3ds():
    verts = struct.pack("<H", len(CUBE_V)) + b"".join(struct.pack("<3f", *v) for v in CUBE_V)
    faces = struct.pack("<H", len(CUBE_TRIS)) + b"".join(struct.pack("<4H", *t, 0) for t in CUBE_TRIS)
    mesh = chunk(0x4100, chunk(0x4110, verts) + chunk(0x4120, faces))
    obj = chunk(0x4000, b"cube\0" + mesh)
    return chunk(0x4D4D, chunk(0x0002, struct.pack("<I", 3)) + chunk(0x3D3D, obj))


def cube_dae():
    pos = " ".join(f"{c}" for v in CUBE_V for c in v)
    idx = " ".join(str(i) for t in CUBE_TRIS for i in t)
    return f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries>
    <geometry id="cube" name="cube">
      <mesh>
        <source id="cube-pos">
          <float_array id="cube-pos-array" count="{3 * len(CUBE_V)}">{pos}</float_array>
          <technique_common>
            <accessor source="#cube-pos-array" count="{len(CUBE_V)}" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>
        <triangles count="{len(CUBE_TRIS)}">
          <input semantic="VERTEX" source="#cube-vtx" offset="0"/>
          <p>{idx}</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="cube-node"><instance_geometry url="#cube"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""


def cube_buffer():
    pos = b"".join(struct.pack("<3f", *v) for v in CUBE_V)
    idx = b"".join(struct.pack("<3H", *t) for t in CUBE_TRIS)
    return pos, idx


def gltf1_cube():
    pos, idx = cube_buffer()
    data = pos + idx
    uri = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    doc = {
        "asset": {"version": "1.0"},
        "scene": "scene0",
        "scenes": {"scene0": {"nodes": ["node0"]}},
        "nodes": {"node0": {"meshes": ["mesh0"]}},
        "meshes": {"mesh0": {"primitives": [
            {"attributes": {"POSITION": "acc_pos"}, "indices": "acc_idx", "mode": 4}]}},
        "accessors": {
            "acc_pos": {"bufferView": "bv_pos", "byteOffset": 0, "byteStride": 12,
                        "componentType": 5126, "count": len(CUBE_V), "type": "VEC3",
                        "min": [-0.5] * 3, "max": [0.5] * 3},
            "acc_idx": {"bufferView": "bv_idx", "byteOffset": 0, "componentType": 5123,
                        "count": 3 * len(CUBE_TRIS), "type": "SCALAR"},
        },
        "bufferViews": {
            "bv_pos": {"buffer": "buf", "byteOffset": 0, "byteLength": len(pos), "target": 34962},
            "bv_idx": {"buffer": "buf", "byteOffset": len(pos), "byteLength": len(idx),
                       "target": 34963},
        },
        "buffers": {"buf": {"uri": uri, "byteLength": len(data), "type": "arraybuffer"}},
    }
    return json.dumps(doc, indent=1) + "\n"


def gltf1_escaping_buffer():
    doc = json.loads(gltf1_cube())
    doc["buffers"]["buf"]["uri"] = "/etc/passwd"
    return json.dumps(doc, indent=1) + "\n"


def gltf2_cube(material):
    pos, idx = cube_buffer()
    data = pos + idx
    uri = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "materials": [material],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(CUBE_V), "type": "VEC3",
             "min": [-0.5] * 3, "max": [0.5] * 3},
            {"bufferView": 1, "componentType": 5123, "count": 3 * len(CUBE_TRIS), "type": "SCALAR"},
        ],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx)}],
        "buffers": [{"uri": uri, "byteLength": len(data)}],
    }
    return json.dumps(doc, indent=1) + "\n"


def main():
    os.makedirs(HERE, exist_ok=True)
    write("cube.off", off_cube())
    write("cube.3ds", cube_3ds())
    write("cube.dae", cube_dae())
    # The same Collada file as an exporter on Windows may write it: UTF-8 with a BOM, and
    # UTF-16 (little endian, with its BOM).
    write("cube_bom.dae", b"\xef\xbb\xbf" + cube_dae().encode("utf-8"))
    write("cube_utf16.dae", b"\xff\xfe" + cube_dae().encode("utf-16-le"))
    write("cube_gltf1.gltf", gltf1_cube())
    # glTF 1.0's buffers are an object keyed by id; their URIs are checked all the same.
    write("gltf1_outside_buffer.gltf", gltf1_escaping_buffer())
    # A material whose normal texture's scale is a string: assimp refuses the whole file
    # for it (as assimp-testmodels' glTF2/wrongTypes/badNumber.gltf).
    write("cube_bad_material.gltf",
          gltf2_cube({"name": "m", "normalTexture": {"index": 0, "scale": "not a number"}}))
    # One triangle facing -z: the automatic camera's three-quarter view (from +z) sees
    # its back.
    write("back_triangle.obj", "v 0 0 0\nv 0 1 0\nv 1 0 0\nf 1 2 3\n")
    # An ASCII STL with an empty solid after a full one (as assimp-testmodels'
    # STL/triangle_with_empty_solid.stl): the empty one's mesh has no primitive type.
    write("triangle_empty_solid.stl",
          "solid tri\n facet normal 0 0 1\n  outer loop\n   vertex 1 1 0\n   vertex -1 1 0\n"
          "   vertex 0 -1 0\n  endloop\n endfacet\nendsolid\nsolid empty\nendsolid\n")
    # Lines only (an OFF or OBJ of a wire frame): refused with a clear message.
    write("lines_only.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n")


if __name__ == "__main__":
    main()
