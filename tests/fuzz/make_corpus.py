#!/usr/bin/env python3
"""Rebuilds the seed corpora in tests/fuzz/corpus/ (checked in; run this only to change them).

Sources: a small subset of Debian's assimp-testmodels package (/usr/share/assimp/models;
BSD-3-clause like assimp, the glTF-Asset-Generator files MIT; valid and deliberately
malformed models), the project's own tests/data/models and tests/data/bad, and a few
hand-written scene files and render inputs. External glTF buffers are embedded as data
URIs, because the fuzzer writes each input alone into a scratch directory.
"""
import base64
import json
import os
import shutil
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
ASSIMP = "/usr/share/assimp/models"
OUT = os.path.join(HERE, "corpus")

OBJ = ["OBJ/box.obj", "OBJ/box_longline.obj", "OBJ/box_without_lineending.obj", "OBJ/box_UTF16BE.obj",
       "OBJ/concave_polygon.obj", "OBJ/cube_usemtl.obj", "OBJ/cube_with_vertexcolors.obj",
       "OBJ/cube_with_vertexcolors_uni.obj", "OBJ/empty_mat.obj", "OBJ/multiple_spaces.obj",
       "OBJ/number_formats.obj", "OBJ/point_cloud.obj", "OBJ/regr_3429812.obj",
       "OBJ/space_in_material_name.obj", "OBJ/testline.obj", "OBJ/testmixed.obj", "OBJ/testpoints.obj",
       "invalid/malformed.obj", "invalid/malformed2.obj"]
PLY = ["PLY/cube.ply", "PLY/cube_binary.ply", "PLY/cube_uv.ply", "PLY/float-color.ply",
       "PLY/issue623.ply", "PLY/points.ply"]
STL = ["STL/triangle.stl", "STL/triangle_with_empty_solid.stl", "STL/triangle_with_two_solids.stl",
       "STL/formatDetection"]
GLTF = ["glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb",
        "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
        "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf",
        "glTF2/IndexOutOfRange/IndexOutOfRange.gltf", "glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf",
        "glTF2/IncorrectVertexArrays/Cube.gltf", "glTF2/RecursiveNodes/RecursiveNodes.gltf",
        "glTF2/TestNoRootNode/NoScene.gltf", "glTF2/TestNoRootNode/SceneWithoutNodes.gltf",
        "glTF2/cameras/Cameras.gltf", "glTF2/wrongTypes/badArray.gltf", "glTF2/wrongTypes/badNumber.gltf",
        "glTF2/wrongTypes/badUint.gltf", "glTF2/MissingBin/BoxTextured.gltf",
        "glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf",
        "glTF2/simple_skin/simple_skin.gltf"] + [
        "glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_%02d.gltf" % i for i in range(16)]

SCENES = {
    "minimal.json": {"models": [{"file": "cube.obj"}]},
    "full.json": {
        "version": 1, "image": {"width": 64, "height": 48, "background": [0.1, 0.2, 0.3]},
        "camera": {"eye": [3, 2, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "near": 0.1, "far": 50},
        "ambient": [0.1, 0.1, 0.1],
        "lights": [{"direction": [0.3, 0.6, 1], "color": [1, 1, 1]}, {"direction": [-1, 0, 0], "color": [0.2, 0.3, 0.4]}],
        "models": [{"file": "cube.obj", "transform": {"scale": 0.5, "rotate_deg": [10, 20, 30], "translate": [0, 0.5, 0]},
                    "material": {"ambient": [0.2, 0.2, 0.2], "diffuse": [0.8, 0.1, 0.1], "specular": [1, 1, 1], "shininess": 32}},
                   {"file": "tetra.ply", "crease_angle_deg": 30}, {"file": "tri.stl"}],
        "shading": {"model": "gouraud", "method": "reference", "perspective_correct": True},
        "cull": "none", "two_sided": True},
    "flat.json": {"shading": {"model": "flat"}, "lights": [], "models": [{"file": "tetra.ply"}], "cull": "back"},
    "phong.json": {"shading": {"model": "phong", "method": "exact"}, "models": [{"file": "tri.stl",
                   "material": {"shininess": 10000}}], "image": {"width": 1, "height": 1}},
    "shininess0.json": {"models": [{"file": "cube.obj", "material": {"shininess": 0}}]},
    "badkey.json": {"models": [{"file": "cube.obj", "colour": [1, 0, 0]}]},
    "missing.json": {"models": [{"file": "nope.obj"}]},
}

# What the parallel OBJ reader (src/io/obj_reader.cc) cuts, resolves and splits: relative
# indices, quads (one concave), every corner form, CRLF with a byte order mark, groups and
# materials (tests/test_obj_reader.cc has the same cases at size).
OBJ_SEEDS = {
    "parallel_relative_quads.obj": "o a\nv 0 0 0\nv 1 0 0.1\nv 1 1 0\nv 0 1 0.2\nf -4 -3 -2 -1\n"
                                   "v 0 3 0\nv 2 3 0\nv 1 3 0.25\nv 1 3 2\nf -4 -1 -3 -2\nf 1 2 -1\n",
    "parallel_forms.obj": "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                          "vn 0 0 1\nvn 0 0.6 0.8\ng one\nusemtl red\ns 1\nf 1/1/1 2/2/1 3/3/2\n"
                          "g two\nf 2//1 4//2 3//2\n",
    "parallel_texcoords.obj": "v -0 .5 5.\nv 1e2 -1.5E-2 2.e1\nv 0.1234567890123456789 3 -.25e+1\n"
                              "vt 0 0\nvt 1 0\nf 1/1 2/2 3/-1\n",
    "parallel_crlf_bom.obj": "\ufeffv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nvn 0 0 1\r\n"
                             "f 1//1 2//1 3//1\r\n",
}


def copy(src, target, name=None):
    os.makedirs(os.path.join(OUT, target), exist_ok=True)
    shutil.copyfile(src, os.path.join(OUT, target, name or os.path.basename(src)))


def embed_gltf(src, target):
    with open(src, "rb") as f:
        raw = f.read()
    try:
        doc = json.loads(raw)
    except ValueError:
        return copy(src, target)  # malformed on purpose: keep as is
    for key in ("buffers", "images"):
        for item in doc.get(key, []) if isinstance(doc, dict) else []:
            uri = item.get("uri") if isinstance(item, dict) else None
            if isinstance(uri, str) and not uri.startswith("data:"):
                path = os.path.join(os.path.dirname(src), uri)
                if key == "images":
                    del item["uri"]  # textures do not matter to fastshade; keep seeds small
                elif os.path.exists(path):
                    with open(path, "rb") as f:
                        item["uri"] = "data:application/octet-stream;base64," + base64.b64encode(f.read()).decode()
    name = os.path.basename(os.path.dirname(src)) + "_" + os.path.basename(src)
    os.makedirs(os.path.join(OUT, target), exist_ok=True)
    with open(os.path.join(OUT, target, name), "w") as f:
        json.dump(doc, f, separators=(",", ":"))


def render_seeds():
    # Byte strings in the layout fuzz_render.cc reads (FuzzedDataProvider takes integers
    # from the end of the input, so these are only starting points for the mutator).
    os.makedirs(os.path.join(OUT, "render"), exist_ok=True)
    import random
    rng = random.Random(8)
    for i in range(24):
        data = bytes(rng.randrange(256) for _ in range(64 + 16 * i))
        with open(os.path.join(OUT, "render", "random_%02d" % i), "wb") as f:
            f.write(data)


def main():
    if not os.path.isdir(ASSIMP):
        sys.exit("install assimp-testmodels first (apt-get install assimp-testmodels)")
    # Everything but the regression inputs (regress-*, kept by hand: each is a fuzz
    # finding, docs/ROBUSTNESS.md) is rebuilt.
    for target in os.listdir(OUT) if os.path.isdir(OUT) else []:
        for name in os.listdir(os.path.join(OUT, target)):
            if not name.startswith("regress-"):
                os.remove(os.path.join(OUT, target, name))
    for rel in OBJ:
        copy(os.path.join(ASSIMP, rel), "obj", "assimp_" + os.path.basename(rel))
    for rel in PLY:
        copy(os.path.join(ASSIMP, rel), "ply", "assimp_" + os.path.basename(rel))
    for rel in STL:
        copy(os.path.join(ASSIMP, rel), "stl", "assimp_" + os.path.basename(rel))
    for rel in GLTF:
        src = os.path.join(ASSIMP, rel)
        if src.endswith(".glb"):
            copy(src, "gltf", "assimp_" + os.path.basename(rel))
        else:
            embed_gltf(src, "gltf")
    for folder in ("models", "bad", "models/gltf"):
        base = os.path.join(REPO, "tests", "data", folder)
        for name in sorted(os.listdir(base)):
            ext = os.path.splitext(name)[1].lower()
            target = {".obj": "obj", ".ply": "ply", ".stl": "stl", ".gltf": "gltf", ".glb": "gltf"}.get(ext)
            if target:
                copy(os.path.join(base, name), target, folder.replace("/", "_") + "_" + name)
    for name, text in OBJ_SEEDS.items():
        with open(os.path.join(OUT, "obj", name), "w", encoding="utf-8", newline="") as f:
            f.write(text)
    os.makedirs(os.path.join(OUT, "scene"), exist_ok=True)
    for name, doc in SCENES.items():
        with open(os.path.join(OUT, "scene", name), "w") as f:
            json.dump(doc, f, indent=1)
    render_seeds()


if __name__ == "__main__":
    main()
