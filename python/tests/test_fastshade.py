"""The Python module against the command: the same settings give the same bytes; numpy
meshes give the file's picture; every bad argument is one clear exception; the GIL is
released while a frame renders. Run by CTest (python_tests) with PYTHONPATH set to the
build's python/ folder and FASTSHADE_CLI to the command."""
import os
import subprocess
import threading
import time
import types

import numpy as np
import pytest

import fastshade

CLI = os.environ.get("FASTSHADE_CLI", "fastshade")
DATA = os.environ.get("FASTSHADE_TEST_DATA", os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data"))
CUBE = os.path.join(DATA, "models", "cube.obj")
STL = os.path.join(DATA, "models", "cube_binary.stl")
GLB = os.path.join(DATA, "models", "scene.glb")


def cli_png(tmp_path, *args):
    """The PNG bytes `fastshade render` writes for these arguments."""
    out = tmp_path / "cli.png"
    subprocess.run([CLI, "render", *args, "-o", str(out)], check=True, capture_output=True)
    return out.read_bytes()


def py_png(tmp_path, image):
    out = tmp_path / "py.png"
    fastshade.save(image, out)
    return out.read_bytes()


@pytest.mark.parametrize("model", [CUBE, STL, GLB])
def test_a_file_renders_as_the_command_renders_it(tmp_path, model):
    image = fastshade.render(model, size=(96, 64))
    assert image.shape == (64, 96, 3) and image.dtype == np.uint8
    assert py_png(tmp_path, image) == cli_png(tmp_path, model, "--size", "96x64")


def test_settings_give_the_commands_bytes(tmp_path):
    cases = [
        (dict(shading="gouraud", method="increments"), ["--shading", "gouraud", "--method", "increments"]),
        (dict(samples=1, view="iso", up="+Z"), ["--samples", "1", "--view", "iso", "--up", "+Z"]),
        (dict(background="transparent", color=(0.2, 0.6, 0.9)), ["--background", "transparent", "--color", "0.2,0.6,0.9"]),
        (dict(azimuth=120, elevation=-10, zoom=1.5, orthographic=True),
         ["--azimuth", "120", "--elevation", "-10", "--zoom", "1.5", "--orthographic"]),
        (dict(shininess=8, specular="schlick", background=(1, 1, 1)),
         ["--shininess", "8", "--specular", "schlick", "--background", "1,1,1"]),
        (dict(method="slerp", tolerance=4 / 255, adaptive=True, perspective_correct=True),
         ["--method", "slerp", "--tolerance", str(4 / 255), "--adaptive", "--perspective-correct"]),
    ]
    for kwargs, args in cases:
        image = fastshade.render(STL, size=(80, 60), **kwargs)
        assert py_png(tmp_path, image) == cli_png(tmp_path, STL, "--size", "80x60", *args), kwargs


def test_the_builtin_scene_and_a_scene_dict(tmp_path):
    assert py_png(tmp_path, fastshade.render(size=(64, 36))) == cli_png(tmp_path, "--size", "64x36")
    scene = {"image": {"width": 72, "height": 40}, "models": [{"file": CUBE, "transform": {"rotate_deg": [0, 30, 0]}}],
             "shading": {"model": "gouraud"}}
    scene_file = tmp_path / "scene.json"
    import json
    scene_file.write_text(json.dumps(scene))
    assert py_png(tmp_path, fastshade.render(scene)) == cli_png(tmp_path, str(scene_file))


def test_numpy_meshes_are_the_files_meshes(tmp_path):
    mesh = fastshade.load(CUBE)
    assert mesh.vertices.shape == (24, 3) and mesh.vertices.dtype == np.float32
    assert mesh.faces.shape == (12, 3)
    assert not mesh.vertices.flags.writeable  # a view of the mesh's own storage
    from_file = fastshade.render(CUBE, size=(64, 48))
    # The same arrays as a new Mesh, with the file's normals: the same picture.
    again = fastshade.Mesh(mesh.vertices.copy(), mesh.faces.astype(np.int64), normals=mesh.normals.copy())
    assert np.array_equal(fastshade.render(again, size=(64, 48)), from_file)
    # Any object with .vertices and .faces (trimesh's and Open3D's meshes have them).
    like_trimesh = types.SimpleNamespace(vertices=mesh.vertices.tolist(), faces=mesh.faces.tolist(),
                                         vertex_normals=mesh.normals)
    assert np.array_equal(fastshade.render(like_trimesh, size=(64, 48)), from_file)


def test_vertex_colors_are_drawn():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float64)
    faces = np.array([[0, 1, 2]], dtype=np.int32)
    red = fastshade.render(fastshade.Mesh(vertices, faces, colors=np.array([[255, 0, 0]] * 3, dtype=np.uint8)),
                           size=(48, 48), view="front", shading="flat")
    blue = fastshade.render(fastshade.Mesh(vertices, faces, colors=[[0, 0, 1.0]] * 3), size=(48, 48), view="front",
                            shading="flat")
    centre_red, centre_blue = red[30, 18].astype(int), blue[30, 18].astype(int)
    # The colour is the diffuse term; the white specular term adds to every channel alike.
    assert centre_red[0] - centre_red[2] > 100 and centre_red[1] == centre_red[2], centre_red
    assert centre_blue[2] - centre_blue[0] > 100 and centre_blue[0] == centre_blue[1], centre_blue


def test_renderer_keeps_settings_and_gives_the_same_frames():
    r = fastshade.Renderer(size=(64, 48), shading="gouraud")
    a = r.render(CUBE)
    b = r.render(CUBE, azimuth=90)
    assert np.array_equal(a, fastshade.render(CUBE, size=(64, 48), shading="gouraud"))
    assert np.array_equal(b, fastshade.render(CUBE, size=(64, 48), shading="gouraud", azimuth=90))
    assert not np.array_equal(a, b)
    assert np.array_equal(r.render(CUBE), a)  # a frame is not changed by the one before
    with pytest.raises(TypeError, match="colour"):
        fastshade.Renderer(colour=(1, 0, 0))
    with pytest.raises(ValueError, match="samples"):  # at once, not at the first frame
        fastshade.Renderer(samples=5)


def test_library_errors_are_fastshade_errors(tmp_path):
    with pytest.raises(fastshade.Error, match="nope.obj: no such file") as e:
        fastshade.render(tmp_path / "nope.obj")
    assert isinstance(e.value, RuntimeError) and "\n" not in str(e.value)
    bad = tmp_path / "bad.stl"
    bad.write_text("solid x\n facet normal 0 0 1\n")
    with pytest.raises(fastshade.Error, match="bad.stl"):
        fastshade.load(bad)
    (tmp_path / "model.xyz").write_text("1 2 3\n")
    with pytest.raises(fastshade.Error, match="unknown model format"):
        fastshade.render(tmp_path / "model.xyz")


@pytest.mark.parametrize("kwargs, error, words", [
    (dict(size=(0, 10)), ValueError, "size"),
    (dict(size=(10,)), ValueError, "size"),
    (dict(size="big"), TypeError, "size"),
    (dict(samples=3), ValueError, "samples"),
    (dict(shading="toon"), ValueError, "shading"),
    (dict(method="nope"), ValueError, "method"),
    (dict(background="black"), ValueError, "background"),
    (dict(background=(1, 2, 3)), ValueError, "background"),
    (dict(color=(1, 0)), ValueError, "color"),
    (dict(view="sideways"), ValueError, "view"),
    (dict(up="Q"), ValueError, "up"),
    (dict(elevation=100), ValueError, "elevation"),
    (dict(zoom=0), ValueError, "zoom"),
    (dict(threads=-1), ValueError, "threads"),
    (dict(cull="front"), ValueError, "cull"),
    (dict(specular="nonsense"), ValueError, "specular"),
    (dict(tolerance=2), ValueError, "tolerance"),
    (dict(size=(10.5, 10)), TypeError, "two integers"),
])
def test_bad_settings_name_the_argument(kwargs, error, words):
    with pytest.raises(error, match=words):
        fastshade.render(CUBE, **kwargs)


def test_bad_meshes_name_the_argument():
    v = np.zeros((3, 3), dtype=np.float32)
    f = np.array([[0, 1, 2]])
    with pytest.raises(ValueError, match="vertices: expected shape"):
        fastshade.Mesh(np.zeros((3, 2)), f)
    with pytest.raises(ValueError, match="faces: index 3"):
        fastshade.Mesh(v, [[0, 1, 3]])
    with pytest.raises(ValueError, match="faces: index -1"):
        fastshade.Mesh(v, [[0, 1, -1]])
    with pytest.raises(TypeError, match="faces: expected integer"):
        fastshade.Mesh(v, f.astype(np.float32))
    with pytest.raises(ValueError, match="vertices: row 1 is not finite"):
        fastshade.Mesh(np.array([[0, 0, 0], [np.nan, 0, 0], [1, 1, 1]]), f)
    with pytest.raises(ValueError, match="normals: expected 3 rows"):
        fastshade.Mesh(v, f, normals=np.ones((2, 3)))
    with pytest.raises(ValueError, match="colors: row 0 is outside"):
        fastshade.Mesh(v, f, colors=np.full((3, 3), 2.0))
    with pytest.raises(TypeError, match="vertices: expected an array|vertices: expected numbers"):
        fastshade.Mesh("abc", f)
    with pytest.raises(TypeError, match="model: expected a path"):
        fastshade.render(42)
    with pytest.raises(TypeError, match="needs .faces"):
        fastshade.render(types.SimpleNamespace(vertices=v))
    with pytest.raises(ValueError, match="image"):
        fastshade.save(np.zeros((4, 4), dtype=np.uint8), "x.png")


def test_the_gil_is_released_while_a_frame_renders():
    """Python code runs in another thread while render() works. A counter thread advances
    only while it holds the GIL. Held by render() for the whole call, the GIL would let it
    count for at most a thread switch interval (5 ms, after which a thread waiting for the
    GIL forces a switch) of a render that takes hundreds of milliseconds; released, it
    counts for most of the render (the render's thread and the counter share the cores)."""
    done = threading.Event()
    count = [0]

    def counter():
        while not done.is_set():
            count[0] += 1

    t = threading.Thread(target=counter)
    t.start()
    try:
        time_before = time.perf_counter()
        before = count[0]
        # 4096x4096 with 16 samples on one thread: 0.5 s or more on any machine.
        fastshade.render(STL, size=(4096, 4096), samples=16, threads=1)
        during = count[0] - before
        seconds = time.perf_counter() - time_before
        # The counter's own rate, alone, over 0.2 s.
        start, t0 = count[0], time.perf_counter()
        time.sleep(0.2)
        rate = (count[0] - start) / (time.perf_counter() - t0)
    finally:
        done.set()
        t.join()
    assert seconds > 0.1, seconds  # long enough that 5 ms is a small part of it
    assert during > 0.5 * rate * seconds, (during, rate, seconds)


def test_two_renders_in_two_threads_give_their_own_pictures():
    results = {}

    def job(name, azimuth):
        results[name] = fastshade.render(STL, size=(200, 150), azimuth=azimuth, threads=1)

    threads = [threading.Thread(target=job, args=(n, a)) for n, a in (("a", 10), ("b", 200))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results["a"], fastshade.render(STL, size=(200, 150), azimuth=10, threads=1))
    assert np.array_equal(results["b"], fastshade.render(STL, size=(200, 150), azimuth=200, threads=1))
