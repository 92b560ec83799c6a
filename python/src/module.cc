// fastshade._fastshade: the library for Python (pybind11). numpy arrays in and out; the
// GIL released while a model loads and a frame renders, so that Python threads overlap;
// library errors as fastshade.Error (RuntimeError), bad settings as ValueError or
// TypeError naming the argument. fastshade/__init__.py holds the public functions and
// their documentation; this file holds what touches the library.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "fastshade/fastshade.h"
#include "fastshade/overrides.h"

namespace py = pybind11;

namespace fastshade::python {
namespace {

// `fastshade render`'s default: smooth edges (cli::kRenderSamples).
constexpr int kDefaultSamples = 4;

[[noreturn]] void BadValue(const std::string& argument, const std::string& problem) {
  throw py::value_error(argument + ": " + problem);
}
[[noreturn]] void BadType(const std::string& argument, const std::string& problem) {
  throw py::type_error(argument + ": " + problem);
}

// A (rows, columns) array of `T` from any array-like, after the checks that name the
// argument: the shape, and the kind of its dtype (`floating` for coordinates, integers
// for indices).
enum class Kind { kReal, kIndex };

py::array Checked(const py::handle& value, const std::string& argument, Kind kind, const std::vector<int>& columns) {
  py::array a = py::array::ensure(value);
  if (!a) BadType(argument, "expected an array (numpy or a nested sequence)");
  const char k = a.dtype().kind();
  if (kind == Kind::kIndex && k != 'i' && k != 'u')
    BadType(argument, "expected integer indices, got dtype " + std::string(py::str(a.dtype())));
  if (kind == Kind::kReal && k != 'f' && k != 'i' && k != 'u')
    BadType(argument, "expected numbers, got dtype " + std::string(py::str(a.dtype())));
  bool shapeOk = a.ndim() == 2;
  if (shapeOk) {
    shapeOk = false;
    for (int c : columns) shapeOk |= a.shape(1) == c;
  }
  if (!shapeOk) {
    std::string want;
    for (int c : columns) want += (want.empty() ? "" : " or ") + std::string("(n, ") + std::to_string(c) + ")";
    std::string got = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) got += (d ? ", " : "") + std::to_string(a.shape(d));
    BadValue(argument, "expected shape " + want + ", got " + got + (a.ndim() == 1 ? ",)" : ")"));
  }
  return a;
}

std::vector<Vec3> Vectors(const py::handle& value, const std::string& argument, size_t expectRows) {
  const py::array a = Checked(value, argument, Kind::kReal, {3});
  const auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  if (expectRows != size_t(-1) && size_t(f.shape(0)) != expectRows)
    BadValue(argument,
             "expected " + std::to_string(expectRows) + " rows (one per vertex), got " + std::to_string(f.shape(0)));
  std::vector<Vec3> out(size_t(f.shape(0)));
  const float* in = f.data();
  for (size_t i = 0; i < out.size(); ++i) out[i] = {in[3 * i], in[3 * i + 1], in[3 * i + 2]};
  for (size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y) || !std::isfinite(out[i].z))
      BadValue(argument, "row " + std::to_string(i) + " is not finite (NaN or infinity)");
  return out;
}

Mesh MakeMesh(const py::handle& vertices, const py::handle& faces, const py::handle& normals, const py::handle& colors,
              float creaseAngle) {
  Mesh mesh;
  mesh.positions = Vectors(vertices, "vertices", size_t(-1));
  const py::array fa = Checked(faces, "faces", Kind::kIndex, {3});
  const auto idx = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(fa);
  if (idx.shape(0) == 0) BadValue("faces", "no triangles");
  mesh.indices.resize(size_t(idx.shape(0)) * 3);
  const int64_t* in = idx.data();
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    if (in[i] < 0 || uint64_t(in[i]) >= mesh.positions.size())
      BadValue("faces", "index " + std::to_string(in[i]) + " in row " + std::to_string(i / 3) +
                            " is out of range (0 to " + std::to_string(mesh.positions.size()) + " - 1)");
    mesh.indices[i] = uint32_t(in[i]);
  }
  if (!colors.is_none()) {
    const py::array ca = Checked(colors, "colors", Kind::kReal, {3, 4});
    if (size_t(ca.shape(0)) != mesh.positions.size())
      BadValue("colors", "expected " + std::to_string(mesh.positions.size()) + " rows (one per vertex), got " +
                             std::to_string(ca.shape(0)));
    // uint8 colours are 0..255; others are in [0, 1]. An alpha column is dropped.
    const bool bytes = ca.dtype().kind() == 'u' && ca.dtype().itemsize() == 1;
    const auto c = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(ca);
    const size_t cols = size_t(c.shape(1));
    mesh.colors.resize(mesh.positions.size());
    for (size_t i = 0; i < mesh.colors.size(); ++i) {
      Vec3 v{c.data()[i * cols], c.data()[i * cols + 1], c.data()[i * cols + 2]};
      if (bytes) v = {v.x / 255.0f, v.y / 255.0f, v.z / 255.0f};
      if (!(v.x >= 0 && v.x <= 1 && v.y >= 0 && v.y <= 1 && v.z >= 0 && v.z <= 1))
        BadValue("colors", "row " + std::to_string(i) + " is outside [0, 1] (uint8 colours are 0 to 255)");
      mesh.colors[i] = v;
    }
  }
  if (!normals.is_none()) {
    mesh.normals = Vectors(normals, "normals", mesh.positions.size());
    for (Vec3& n : mesh.normals) {
      const float len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
      if (!(len > 0)) BadValue("normals", "a zero normal");
      n = {n.x / len, n.y / len, n.z / len};
    }
  } else {
    py::gil_scoped_release release;
    ComputeSmoothNormals(mesh, creaseAngle);
  }
  ValidateMesh(mesh, "mesh");
  return mesh;
}

// A view of `data` (rows x cols) that keeps `owner` alive.
template <class T>
py::array View(const T* data, size_t rows, size_t cols, py::handle owner) {
  py::array_t<T> a({py::ssize_t(rows), py::ssize_t(cols)}, {py::ssize_t(cols * sizeof(T)), py::ssize_t(sizeof(T))},
                   data, owner);
  a.attr("setflags")(py::arg("write") = false);  // the mesh's own storage
  return a;
}

// --- settings: the keyword arguments of render(), each checked as `fastshade render` checks
// its option ---------------------------------------------------------------------------

template <class T>
T Get(const py::dict& d, const char* key, const char* type) {
  try {
    return d[key].cast<T>();
  } catch (const py::cast_error&) {
    BadType(key,
            std::string("expected ") + type + ", got " + std::string(py::str(py::type::of(d[key]).attr("__name__"))));
  }
}

std::vector<float> Triple(const py::dict& d, const char* key) {
  const auto v = Get<std::vector<float>>(d, key, "three numbers (R, G, B)");
  if (v.size() != 3) BadValue(key, "expected three numbers (R, G, B), got " + std::to_string(v.size()));
  for (float x : v)
    if (!(x >= 0 && x <= 1)) BadValue(key, "values must be in [0, 1]");
  return v;
}

struct Settings {
  SceneOverrides overrides;
  int threads = 0;
};

Settings ParseSettings(const py::dict& kw) {
  Settings s;
  SceneOverrides& o = s.overrides;
  o.samples = kDefaultSamples;
  for (const auto& [k, v] : kw) {
    if (v.is_none()) continue;
    const std::string key = py::str(k);
    if (key == "size") {
      const auto size = Get<std::vector<int>>(kw, "size", "(width, height), two integers");
      if (size.size() != 2) BadValue("size", "expected (width, height)");
      if (size[0] < 1 || size[1] < 1 || size[0] > kMaxImageSide || size[1] > kMaxImageSide)
        BadValue("size", "each side must be in [1, " + std::to_string(kMaxImageSide) + "]");
      o.width = size[0];
      o.height = size[1];
    } else if (key == "shading") {
      const auto name = Get<std::string>(kw, "shading", "a string");
      o.shading = ParseShadingModel(name);
      if (!o.shading) BadValue("shading", "expected flat, gouraud or phong, got '" + name + "'");
    } else if (key == "method") {
      o.method = Get<std::string>(kw, "method", "a string");
    } else if (key == "specular") {
      o.specular = Get<std::string>(kw, "specular", "a string");
    } else if (key == "samples") {
      const int n = Get<int>(kw, "samples", "an integer");
      if (n != 1 && n != 2 && n != 4 && n != 8 && n != 16) BadValue("samples", "must be 1, 2, 4, 8 or 16");
      o.samples = n;
    } else if (key == "background") {
      if (py::isinstance<py::str>(v)) {
        if (v.cast<std::string>() != "transparent")
          BadValue("background", "expected (R, G, B) or 'transparent', got '" + v.cast<std::string>() + "'");
        o.backgroundMode = BackgroundMode::kTransparent;
      } else {
        o.background = Triple(kw, "background");
        o.backgroundMode = BackgroundMode::kOpaque;
      }
    } else if (key == "color") {
      o.color = Triple(kw, "color");
    } else if (key == "shininess") {
      const float n = Get<float>(kw, "shininess", "a number");
      if (!(n >= 0)) BadValue("shininess", "must be 0 or more");
      o.shininess = n;
    } else if (key == "view") {
      o.view = Get<std::string>(kw, "view", "a string");
      if (!ParseViewPreset(o.view)) BadValue("view", "unknown view '" + o.view + "'");
    } else if (key == "azimuth") {
      o.azimuth = Get<float>(kw, "azimuth", "a number of degrees");
      if (!std::isfinite(*o.azimuth)) BadValue("azimuth", "must be a finite number of degrees");
    } else if (key == "elevation") {
      o.elevation = Get<float>(kw, "elevation", "a number of degrees");
      if (!(*o.elevation >= -90 && *o.elevation <= 90)) BadValue("elevation", "must be in [-90, 90] degrees");
    } else if (key == "zoom") {
      o.zoom = Get<float>(kw, "zoom", "a number");
      if (!(*o.zoom > 0 && *o.zoom <= kMaxZoom)) BadValue("zoom", "must be in (0, 1000]");
    } else if (key == "up") {
      const auto name = Get<std::string>(kw, "up", "a string");
      o.up = ParseUpAxis(name);
      if (!o.up) BadValue("up", "expected +X, -X, +Y, -Y, +Z or -Z, got '" + name + "'");
    } else if (key == "perspective_correct") {
      o.perspectiveCorrect = Get<bool>(kw, "perspective_correct", "a bool");
    } else if (key == "adaptive") {
      o.adaptive = Get<bool>(kw, "adaptive", "a bool");
    } else if (key == "tolerance" || key == "specular_tolerance") {
      const float t = Get<float>(kw, key.c_str(), "a number");
      if (!(t > 0 && t <= 1)) BadValue(key, "must be in (0, 1]");
      (key == "tolerance" ? o.tolerance : o.specularTolerance) = t;
    } else if (key == "orthographic") {
      o.orthographic = Get<bool>(kw, "orthographic", "a bool");
    } else if (key == "two_sided") {
      o.twoSided = Get<bool>(kw, "two_sided", "a bool");
    } else if (key == "cull") {
      const auto name = Get<std::string>(kw, "cull", "a string");
      if (name != "back" && name != "none") BadValue("cull", "expected 'back' or 'none', got '" + name + "'");
      o.cull = name == "back" ? CullMode::kBack : CullMode::kNone;
    } else if (key == "crease_angle") {
      o.creaseAngle = Get<float>(kw, "crease_angle", "a number of degrees");
      if (!(o.creaseAngle >= 0 && o.creaseAngle <= 180)) BadValue("crease_angle", "must be in [0, 180] degrees");
    } else if (key == "max_triangles") {
      const auto n = Get<int64_t>(kw, "max_triangles", "an integer");
      if (n < 1) BadValue("max_triangles", "must be at least 1");
      o.maxTriangles = size_t(n);
    } else if (key == "threads") {
      s.threads = Get<int>(kw, "threads", "an integer");
      if (s.threads < 0) BadValue("threads", "must be 0 (all cores) or more");
    } else {
      throw py::type_error("unexpected keyword argument '" + key + "'");
    }
  }
  return s;
}

py::array ToArray(Image image) {
  const bool alpha = !image.alpha.empty();
  const size_t channels = alpha ? 4 : 3;
  py::array_t<uint8_t> out({py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(channels)});
  uint8_t* dst = out.mutable_data();
  const size_t pixels = size_t(image.width) * size_t(image.height);
  if (!alpha) {
    std::memcpy(dst, image.rgb.data(), pixels * 3);
  } else {
    for (size_t i = 0; i < pixels; ++i) {
      dst[i * 4] = image.rgb[i * 3];
      dst[i * 4 + 1] = image.rgb[i * 3 + 1];
      dst[i * 4 + 2] = image.rgb[i * 3 + 2];
      dst[i * 4 + 3] = image.alpha[i];
    }
  }
  return out;
}

Image FromArray(const py::handle& value) {
  const py::array a = py::array::ensure(value);
  if (!a || a.dtype().kind() != 'u' || a.dtype().itemsize() != 1)
    BadType("image", "expected a uint8 array of shape (height, width, 3 or 4)");
  if (a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4) || a.shape(0) < 1 || a.shape(1) < 1)
    BadValue("image", "expected shape (height, width, 3 or 4)");
  const auto c = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
  Image image(int(c.shape(1)), int(c.shape(0)));
  const size_t pixels = size_t(image.width) * size_t(image.height), channels = size_t(c.shape(2));
  if (channels == 4) image.alpha.resize(pixels);
  for (size_t i = 0; i < pixels; ++i) {
    std::memcpy(&image.rgb[i * 3], c.data() + i * channels, 3);
    if (channels == 4) image.alpha[i] = c.data()[i * 4 + 3];
  }
  return image;
}

// The frame of `scene` under `settings`, the GIL released. `into` keeps its storage
// between calls where the size stays (Renderer).
py::array RenderScene(Scene scene, const Settings& settings, Image* into) {
  {
    py::gil_scoped_release release;
    RenderOptions options;
    options.threads = settings.threads;
    RenderInto(scene, into, options);
  }
  return ToArray(*into);
}

}  // namespace

PYBIND11_MODULE(_fastshade, m) {
  m.doc() = "fastshade's library: see the fastshade package for the documented functions";
  // numpy's C API is looked up once, by a function-local static in pybind11 that imports
  // numpy: done here, while the import holds the GIL on one thread. Done first in a worker
  // thread instead, it deadlocks with another thread that holds the GIL and waits for the
  // same static (two renders finishing at once in a thread pool).
  py::module_::import("numpy");
  (void)py::array_t<uint8_t>(0);
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  // After Error: pybind11 tries the newest translator first, so UsageError, an Error, is
  // a ValueError (a setting that cannot work with this model or scene).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const UsageError& e) {
      // The library names a setting by its command-line option ("--method: ..."); here it
      // is the keyword argument of the same name.
      const std::string message = e.what();
      PyErr_SetString(PyExc_ValueError, message.rfind("--", 0) == 0 ? message.c_str() + 2 : message.c_str());
    }
  });

  py::class_<Mesh>(m, "Mesh")
      .def(py::init([](const py::handle& vertices, const py::handle& faces, const py::handle& normals,
                       const py::handle& colors,
                       float creaseAngle) { return MakeMesh(vertices, faces, normals, colors, creaseAngle); }),
           py::arg("vertices"), py::arg("faces"), py::arg("normals") = py::none(), py::arg("colors") = py::none(),
           py::arg("crease_angle") = 180.0f)
      .def_property_readonly("vertices",
                             [](py::object self) {
                               const Mesh& mesh = self.cast<const Mesh&>();
                               return View(&mesh.positions.data()->x, mesh.positions.size(), 3, self);
                             })
      .def_property_readonly("faces",
                             [](py::object self) {
                               const Mesh& mesh = self.cast<const Mesh&>();
                               return View(mesh.indices.data(), mesh.TriangleCount(), 3, self);
                             })
      .def_property_readonly("normals",
                             [](py::object self) {
                               const Mesh& mesh = self.cast<const Mesh&>();
                               return View(&mesh.normals.data()->x, mesh.normals.size(), 3, self);
                             })
      .def_property_readonly("colors",
                             [](py::object self) -> py::object {
                               const Mesh& mesh = self.cast<const Mesh&>();
                               if (mesh.colors.empty()) return py::none();
                               return View(&mesh.colors.data()->x, mesh.colors.size(), 3, self);
                             })
      .def("__repr__", [](const Mesh& mesh) {
        return "<fastshade.Mesh: " + std::to_string(mesh.positions.size()) + " vertices, " +
               std::to_string(mesh.TriangleCount()) + " triangles>";
      });

  m.def(
      "_load",
      [](const std::string& path, const py::dict& kw) {
        const Settings s = ParseSettings(kw);
        py::gil_scoped_release release;
        return LoadModel(path, LoadOptionsOf(s.overrides));
      },
      py::arg("path"), py::arg("settings"));

  m.def(
      "_render_input",
      [](const std::string& input, const py::dict& kw, Image* into) {
        Settings s = ParseSettings(kw);
        s.overrides.input = input;
        Scene scene;
        {
          py::gil_scoped_release release;
          scene = LoadSceneWithOverrides(s.overrides);
        }
        return RenderScene(std::move(scene), s, into);
      },
      py::arg("input"), py::arg("settings"), py::arg("into"));

  m.def(
      "_render_scene_json",
      [](const std::string& text, const std::string& baseDir, const py::dict& kw, Image* into) {
        const Settings s = ParseSettings(kw);
        Scene scene;
        {
          py::gil_scoped_release release;
          scene = ParseScene(text, baseDir, "scene", LoadOptionsOf(s.overrides));
          ApplyOverrides(scene, s.overrides, SceneSource::kSceneFile);
        }
        return RenderScene(std::move(scene), s, into);
      },
      py::arg("text"), py::arg("base_dir"), py::arg("settings"), py::arg("into"));

  m.def(
      "_render_mesh",
      [](const Mesh& mesh, const py::dict& kw, Image* into) {
        const Settings s = ParseSettings(kw);
        Scene scene;
        {
          py::gil_scoped_release release;
          scene = SceneFromMesh(mesh, "mesh");
          ApplyOverrides(scene, s.overrides, SceneSource::kModel);
        }
        return RenderScene(std::move(scene), s, into);
      },
      py::arg("mesh"), py::arg("settings"), py::arg("into"));

  py::class_<Image>(m, "_Image").def(py::init<>());

  m.def(
      "_save",
      [](const py::handle& image, const std::string& path) {
        const Image img = FromArray(image);
        py::gil_scoped_release release;
        WriteImage(img, path);
      },
      py::arg("image"), py::arg("path"));

  m.def("_simd_target", [] { return ActiveSimdTarget(); });
  // The settings' own checks, before any work (Renderer, batch.render_all).
  m.def("_check_settings", [](const py::dict& kw) { ParseSettings(kw); }, py::arg("settings"));
  m.def("_model_extensions", [] {
    std::vector<std::string> extensions;
    for (const ModelFormat& f : ModelFormats()) extensions.push_back(f.extension);
    return extensions;
  });
}

}  // namespace fastshade::python
