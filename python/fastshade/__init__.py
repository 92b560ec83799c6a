"""fastshade: shaded images of 3D models on the CPU, no GPU and no display.

    import fastshade
    image = fastshade.render("bunny.obj", size=(320, 240))       # numpy uint8, (240, 320, 3)
    fastshade.save(image, "bunny.png")

    mesh = fastshade.Mesh(vertices, faces)                        # numpy (n, 3) and (m, 3)
    image = fastshade.render(mesh, background="transparent")      # (h, w, 4)

    r = fastshade.Renderer(size=(256, 256), shading="gouraud")    # settings kept, frames reused
    frames = [r.render(mesh, azimuth=a) for a in range(0, 360, 10)]

The settings are those of `fastshade render` (docs/PYTHON.md lists them), and the same
settings give the same bytes as the command. Library errors (a missing or broken file) are
fastshade.Error, a RuntimeError with a one-line message naming the file; bad settings are
ValueError or TypeError naming the argument. The GIL is released while a model loads and a
frame renders, so renders in Python threads run at the same time.
"""
import json
import os

from ._fastshade import Error, Mesh, _Image, _check_settings, _load, _render_input, _render_mesh, _render_scene_json
from ._fastshade import _save, _simd_target

__all__ = ["Error", "Mesh", "Renderer", "check_settings", "load", "render", "save", "simd_target"]


def _as_mesh(model):
    """A fastshade.Mesh from an object with .vertices and .faces (trimesh, Open3D)."""
    vertices = model.vertices
    faces = getattr(model, "faces", None)
    if faces is None:
        faces = getattr(model, "triangles", None)  # Open3D's TriangleMesh
    if faces is None:
        raise TypeError(f"model: a {type(model).__name__} with .vertices needs .faces (or .triangles) too")
    normals = getattr(model, "vertex_normals", None)
    colors = getattr(model, "vertex_colors", None)
    # Open3D gives empty Vector3dVectors where a mesh has none; trimesh computes normals.
    if normals is not None and len(normals) != len(vertices):
        normals = None
    if colors is not None and len(colors) != len(vertices):
        colors = None
    return Mesh(vertices, faces, normals=normals, colors=colors)


def _render(model, settings, into):
    if model is None:
        return _render_input("", settings, into)  # the built-in scene
    if isinstance(model, Mesh):
        return _render_mesh(model, settings, into)
    if isinstance(model, (str, os.PathLike)):
        return _render_input(os.fspath(model), settings, into)
    if isinstance(model, dict):
        # A scene with the scene file's keys; its model paths are relative to the current
        # directory.
        try:
            text = json.dumps(model)
        except (TypeError, ValueError) as e:
            raise TypeError(f"model: a scene dict must hold JSON values: {e}") from None
        return _render_scene_json(text, os.getcwd(), settings, into)
    if hasattr(model, "vertices"):
        return _render_mesh(_as_mesh(model), settings, into)
    raise TypeError(
        "model: expected a path, a scene dict, a fastshade.Mesh or an object with .vertices and .faces, "
        f"got {type(model).__name__}")


def render(model=None, *, size=None, shading=None, method=None, specular=None, samples=None, background=None,
           color=None, shininess=None, view=None, azimuth=None, elevation=None, zoom=None, up=None,
           orthographic=None, two_sided=None, cull=None, crease_angle=None, max_triangles=None, threads=0,
           perspective_correct=None, adaptive=None, tolerance=None, specular_tolerance=None):
    """Renders `model` and returns the image as a numpy uint8 array.

    model: a model file's path (any format `fastshade formats` lists), a scene file (.json),
        a scene dict with the scene file's keys, a fastshade.Mesh, an object with .vertices
        (n, 3) and .faces (m, 3) arrays (trimesh, Open3D; .vertex_normals and .vertex_colors
        are used when present), or None for the built-in teapot scene.
    size: (width, height); default the scene's (1280x720 for a model).
    shading: "flat", "gouraud" or "phong" (default: the scene's, phong for a model).
    method: a method of the shading model (`fastshade methods`), e.g. "increments".
    specular: the specular evaluator, e.g. "schlick" or "auto" (docs/SPECULAR.md).
    samples: samples per pixel for anti-aliasing, 1, 2, 4, 8 or 16 (default 4).
    background: (r, g, b) in [0, 1], or "transparent" for an (h, w, 4) image whose alpha is
        each pixel's covered share.
    color: (r, g, b) in [0, 1] for every model, over the file's colours.
    shininess: the specular exponent of every material.
    view: the automatic camera's preset: front, back, left, right, top, bottom, iso or
        three-quarter; azimuth and elevation (degrees) and zoom move it.
    up: the model's up axis, "+X", "-X", "+Y", "-Y", "+Z" or "-Z" ("+Z" for most STL).
    orthographic, two_sided, perspective_correct: bools; cull: "back" or "none".
    adaptive: the diffuse-only model where no highlight can show (docs/HIGHLIGHTS.md).
    tolerance: the error in (0, 1] an accelerated Phong method may add; specular_tolerance
        that of the specular evaluator (docs/PHONG.md, docs/SPECULAR.md).
    crease_angle: degrees for computed normals (default 180: smooth).
    max_triangles: refuse a model with more triangles.
    threads: render threads (0: all cores); the image is the same at any count.

    Returns an array of shape (height, width, 3), or (height, width, 4) with a transparent
    background. Raises fastshade.Error for a file that cannot be read or rendered, and
    ValueError or TypeError naming the argument for a bad setting.
    """
    settings = dict(size=size, shading=shading, method=method, specular=specular, samples=samples,
                    background=background, color=color, shininess=shininess, view=view, azimuth=azimuth,
                    elevation=elevation, zoom=zoom, up=up, orthographic=orthographic, two_sided=two_sided, cull=cull,
                    crease_angle=crease_angle, max_triangles=max_triangles, threads=threads,
                    perspective_correct=perspective_correct, adaptive=adaptive, tolerance=tolerance,
                    specular_tolerance=specular_tolerance)
    return _render(model, settings, _Image())


def check_settings(**settings):
    """Raises the TypeError or ValueError that render(**settings) would, without rendering:
    an unknown keyword or a bad value."""
    for key in settings:
        if key not in render.__kwdefaults__:
            raise TypeError(f"render() got an unexpected keyword argument '{key}'")
    _check_settings(settings)


class Renderer:
    """Keeps render settings and the frame's storage between calls, for loops that render
    many frames (turntables, datasets):

        r = fastshade.Renderer(size=(256, 256), samples=4)
        for angle in range(0, 360, 5):
            frame = r.render(mesh, azimuth=angle)

    The keyword arguments are render()'s; those given to render() override them for that
    call. The returned arrays are new each time (the storage reused is the library's image).
    """

    def __init__(self, **settings):
        check_settings(**settings)  # a bad setting fails here, not at the first frame
        self._settings = dict(settings)
        self._image = _Image()

    def render(self, model=None, **overrides):
        check_settings(**overrides)
        settings = dict(render.__kwdefaults__)
        settings.update(self._settings)
        settings.update(overrides)
        return _render(model, settings, self._image)


def load(path, *, crease_angle=None, max_triangles=None):
    """Loads a model file as a fastshade.Mesh (every mesh of the file merged, node
    transforms applied, smooth normals computed where the file has none). Raises
    fastshade.Error naming the file and the problem."""
    return _load(os.fspath(path), dict(crease_angle=crease_angle, max_triangles=max_triangles))


def save(image, path):
    """Writes a uint8 array of shape (h, w, 3) or (h, w, 4) as PNG (or PPM for 3 channels),
    by the extension; through a temporary file, so a failure leaves no partial file."""
    _save(image, os.fspath(path))


def simd_target():
    """The SIMD target the kernels run on this CPU (e.g. "AVX2")."""
    return _simd_target()
