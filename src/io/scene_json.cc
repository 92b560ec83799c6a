// Scene files (docs/scene-format.md, version 1) read with nlohmann::json.
//
// The reader is strict on purpose: an unknown key, a duplicate key or a wrong type is an
// error naming the key and where it is, because a silently ignored typo ("colour",
// "shinyness") renders a plausible but wrong image that nobody notices.

#include <errno.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/io.h"
#include "io/read_file.h"
#include "fastshade/scene.h"
#include "geometry/auto_view.h"

namespace fastshade {
namespace {

using Json = nlohmann::json;

constexpr int kSceneVersion = 1;

// Paths name a value the way a reader would look it up: models[0].material.shininess.
std::string Child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string Element(const std::string& path, size_t index) {
  return path + "[" + std::to_string(index) + "]";
}
std::string Where(const std::string& path) {
  return path.empty() ? "at the top level" : "in " + path;
}

// nlohmann keeps the last of two equal keys without a word; this parse callback turns a
// duplicate into an error naming the key and the object it is in.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(std::string source) : source_(std::move(source)) {}

  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    using Event = Json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        frames_.push_back(Frame{event == Event::array_start, ChildPath(), {}, {}, 0});
        break;
      case Event::object_end:
      case Event::array_end:
        if (!frames_.empty()) frames_.pop_back();
        ElementDone();
        break;
      case Event::key: {
        if (frames_.empty()) break;
        Frame& frame = frames_.back();
        frame.last_key = parsed.get<std::string>();
        if (!frame.keys.insert(frame.last_key).second) {
          throw Error(source_ + ": duplicate key \"" + frame.last_key + "\" " + Where(frame.path));
        }
        break;
      }
      case Event::value:
        ElementDone();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool is_array;
    std::string path;
    std::set<std::string> keys;
    std::string last_key;
    size_t elements;  // completed elements of an array
  };

  // The path of a value that starts now inside the innermost open object or array.
  std::string ChildPath() const {
    if (frames_.empty()) return "";
    const Frame& top = frames_.back();
    return top.is_array ? Element(top.path, top.elements) : Child(top.path, top.last_key);
  }
  void ElementDone() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().elements;
  }

  std::string source_;
  std::vector<Frame> frames_;
};

// "line L, column C" of a byte position as nlohmann reports it: the 1-based count of
// bytes read, so the offending byte is text[byte - 1] (byte is size + 1 at end of input).
std::string LineColumn(const std::string& text, size_t byte) {
  const size_t index = std::min(byte > 0 ? byte - 1 : 0, text.size());
  size_t line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < index; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(index - line_start + 1);
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at line
// 1, column 2: " prefix, whose position we replace by ours. The "last read" excerpt it
// quotes can hold invalid UTF-8 (that may be the error); such bytes become '?' so the
// message stays printable.
std::string ParseErrorDetail(const std::string& what) {
  const size_t column = what.find("column ");
  const size_t colon = column == std::string::npos ? column : what.find(": ", column);
  const size_t bracket = what.find("] ");
  std::string detail = colon != std::string::npos     ? what.substr(colon + 2)
                       : bracket != std::string::npos ? what.substr(bracket + 2)
                                                      : what;
  for (char& c : detail) {
    if (static_cast<unsigned char>(c) >= 0x80) c = '?';
  }
  return detail;
}

// One model entry, checked but not loaded yet: the whole file is checked before the
// first (possibly large) model is loaded, so a typo near the end fails at once.
struct ModelSpec {
  std::string path;
  LoadOptions options;
  Transform transform;
  std::optional<Material> material;  // empty: the file's materials
};

class SceneReader {
 public:
  SceneReader(std::string source, std::string base_dir, const LoadOptions& options)
      : source_(std::move(source)), base_dir_(std::move(base_dir)), options_(options) {}

  Scene Read(const Json& root) {
    if (!root.is_object()) Fail("a scene must be a JSON object");
    CheckKeys(root, "",
              {"version", "image", "camera", "ambient", "lights", "models", "shading", "cull",
               "two_sided", "max_triangles", "up", "view", "projection"});
    Scene scene;
    if (const Json* v = Find(root, "version")) ReadVersion(*v);
    // The triangle budget is for the whole scene; the file may lower the caller's budget
    // (LoadOptions::max_triangles, fastshade --max-triangles), never raise it.
    uint64_t budget = options_.max_triangles;
    if (const Json* v = Find(root, "max_triangles")) {
      budget = std::min<uint64_t>(budget, uint64_t(PositiveInt(*v, "max_triangles")));
    }
    if (const Json* v = Find(root, "image")) ReadImage(*v, "image", scene);
    if (const Json* v = Find(root, "camera")) scene.camera = ReadCamera(*v, "camera");
    if (const Json* v = Find(root, "view")) {
      if (scene.camera) Fail("\"view\" places the automatic camera, and the scene sets \"camera\": keep one");
      scene.view = ReadView(*v, "view");
    }
    if (const Json* v = Find(root, "up")) {
      const std::optional<UpAxis> up = ParseUpAxis(String(*v, "up"));
      if (!up) Fail("up must be one of \"+X\", \"-X\", \"+Y\", \"-Y\", \"+Z\", \"-Z\"");
      scene.up = *up;
    }
    if (const Json* v = Find(root, "projection")) {
      const std::string name = String(*v, "projection");
      if (name != "perspective" && name != "orthographic")
        Fail("projection must be \"perspective\" or \"orthographic\"");
      scene.projection = name == "orthographic" ? Projection::kOrthographic : Projection::kPerspective;
    }
    if (const Json* v = Find(root, "ambient")) scene.ambient = Vector(*v, "ambient");
    if (const Json* v = Find(root, "lights")) scene.lights = ReadLights(*v, "lights");
    const Json* models = Find(root, "models");
    if (!models) Fail("missing key \"models\" at the top level (a scene needs a model)");
    const std::vector<ModelSpec> specs = ReadModels(*models, "models");
    if (const Json* v = Find(root, "shading")) scene.shading = ReadShading(*v, "shading");
    if (const Json* v = Find(root, "cull")) scene.cull = ReadCull(*v, "cull");
    if (const Json* v = Find(root, "two_sided")) scene.two_sided = Bool(*v, "two_sided");

    // LoadModel's errors already name the model file, so they pass through unchanged.
    uint64_t used = 0;
    for (const ModelSpec& spec : specs) {
      Mesh mesh;
      LoadOptions options = spec.options;
      options.max_triangles = size_t(budget - used);
      try {
        mesh = LoadModel(spec.path, options);
      } catch (const Error& e) {
        const std::string what = e.what();
        if (used == 0 || what.find("more than the limit of") == std::string::npos) throw;
        throw Error(what + " left of the scene's budget of " + std::to_string(budget) +
                    " triangles (" + std::to_string(used) + " used by the models before it)");
      }
      used += mesh.TriangleCount();
      if (used > budget) {  // cannot happen (the loader checks), but never wrap around
        Fail("the models have more than the budget of " + std::to_string(budget) + " triangles");
      }
      AddModel(scene, std::move(mesh), spec.transform, spec.material, spec.path);
    }
    return scene;
  }

 private:
  [[noreturn]] void Fail(const std::string& message) const {
    throw Error(source_ + ": " + message);
  }

  static const Json* Find(const Json& object, const char* key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  void CheckKeys(const Json& object, const std::string& path,
                 std::initializer_list<const char*> allowed) const {
    for (const auto& [key, value] : object.items()) {
      bool known = false;
      for (const char* name : allowed) known = known || key == name;
      if (!known) Fail("unknown key \"" + key + "\" " + Where(path));
    }
  }

  const Json& Object(const Json& value, const std::string& path) const {
    if (!value.is_object()) Fail(path + " must be an object");
    return value;
  }

  float Number(const Json& value, const std::string& path) const {
    if (!value.is_number()) Fail(path + " must be a number");
    // JSON has no inf or NaN, but 1e999 parses to inf and 1e39 overflows a float.
    const float f = static_cast<float>(value.get<double>());
    if (!std::isfinite(f)) Fail(path + " must be a finite number");
    return f;
  }

  Vec3 Vector(const Json& value, const std::string& path) const {
    const auto bad = [&] { Fail(path + " must be an array of 3 finite numbers"); };
    if (!value.is_array() || value.size() != 3) bad();
    Vec3 v;
    for (int i = 0; i < 3; ++i) {
      if (!value[size_t(i)].is_number()) bad();
      v[i] = static_cast<float>(value[size_t(i)].get<double>());
      if (!std::isfinite(v[i])) bad();
    }
    return v;
  }

  bool Bool(const Json& value, const std::string& path) const {
    if (!value.is_boolean()) Fail(path + " must be true or false");
    return value.get<bool>();
  }

  std::string String(const Json& value, const std::string& path) const {
    if (!value.is_string()) Fail(path + " must be a string");
    return value.get<std::string>();
  }

  // Accepts 1280 and also 1280.0 (what Python's json writes for a float), nothing else.
  int PositiveInt(const Json& value, const std::string& path) const {
    const auto bad = [&] { Fail(path + " must be a positive integer"); };
    if (value.is_number_unsigned()) {
      const uint64_t u = value.get<uint64_t>();
      if (u == 0 || u > uint64_t(INT_MAX)) bad();
      return int(u);
    }
    if (value.is_number_float()) {
      const double d = value.get<double>();
      if (!(d >= 1 && d <= double(INT_MAX) && d == std::floor(d))) bad();
      return int(d);
    }
    bad();  // a negative integer or not a number
    return 0;
  }

  void ReadVersion(const Json& value) const {
    if (!value.is_number_integer() || value.get<int64_t>() != kSceneVersion) {
      Fail("unsupported version " + value.dump() + " (this fastshade reads version " +
           std::to_string(kSceneVersion) + ")");
    }
  }

  void ReadImage(const Json& value, const std::string& path, Scene& scene) const {
    CheckKeys(Object(value, path), path, {"width", "height", "background", "samples"});
    if (const Json* v = Find(value, "width")) scene.width = PositiveInt(*v, Child(path, "width"));
    if (const Json* v = Find(value, "height")) {
      scene.height = PositiveInt(*v, Child(path, "height"));
    }
    if (const Json* v = Find(value, "background")) {
      if (v->is_string()) {
        if (v->get<std::string>() != "transparent")
          Fail(Child(path, "background") + " must be an array of 3 finite numbers or \"transparent\"");
        scene.background_mode = BackgroundMode::kTransparent;
      } else {
        scene.background = Vector(*v, Child(path, "background"));
      }
    }
    if (const Json* v = Find(value, "samples")) {
      const int samples = PositiveInt(*v, Child(path, "samples"));
      if (std::find(std::begin(kSampleCounts), std::end(kSampleCounts), samples) == std::end(kSampleCounts))
        Fail(Child(path, "samples") + " must be 1, 2, 4, 8 or 16, not " + std::to_string(samples));
      scene.samples = samples;
    }
  }

  // A preset, then the numbers over it; the ranges are ValidateScene's.
  AutoView ReadView(const Json& value, const std::string& path) const {
    CheckKeys(Object(value, path), path, {"preset", "azimuth", "elevation", "zoom"});
    AutoView view;
    if (const Json* v = Find(value, "preset")) {
      const std::optional<AutoView> preset = ParseViewPreset(String(*v, Child(path, "preset")));
      if (!preset) {
        std::string names;
        for (const char* const* n = ViewPresetNames(); *n; ++n) names += std::string(names.empty() ? "" : ", ") + *n;
        Fail(Child(path, "preset") + " must be one of " + names);
      }
      view = *preset;
    }
    if (const Json* v = Find(value, "azimuth")) view.azimuth_deg = Number(*v, Child(path, "azimuth"));
    if (const Json* v = Find(value, "elevation")) view.elevation_deg = Number(*v, Child(path, "elevation"));
    if (const Json* v = Find(value, "zoom")) view.zoom = Number(*v, Child(path, "zoom"));
    return view;
  }

  Camera ReadCamera(const Json& value, const std::string& path) const {
    CheckKeys(Object(value, path), path, {"eye", "target", "up", "fov_y", "near", "far"});
    Camera camera;
    if (const Json* v = Find(value, "eye")) camera.eye = Vector(*v, Child(path, "eye"));
    if (const Json* v = Find(value, "target")) camera.target = Vector(*v, Child(path, "target"));
    if (const Json* v = Find(value, "up")) camera.up = Vector(*v, Child(path, "up"));
    if (const Json* v = Find(value, "fov_y")) camera.fov_y = Number(*v, Child(path, "fov_y"));
    if (const Json* v = Find(value, "near")) camera.near = Number(*v, Child(path, "near"));
    if (const Json* v = Find(value, "far")) camera.far = Number(*v, Child(path, "far"));
    return camera;
  }

  std::vector<DirectionalLight> ReadLights(const Json& value, const std::string& path) const {
    if (!value.is_array()) Fail(path + " must be an array");
    // An explicit [] means no lights (ambient only), unlike a missing key.
    std::vector<DirectionalLight> lights;
    for (size_t i = 0; i < value.size(); ++i) {
      const std::string at = Element(path, i);
      const Json& entry = Object(value[i], at);
      CheckKeys(entry, at, {"direction", "color"});
      DirectionalLight light;
      if (const Json* v = Find(entry, "direction")) {
        const std::string where = Child(at, "direction");
        light.direction = Vector(*v, where);
        // The renderer normalizes L; a zero (or underflowing) vector has no direction and
        // one whose length overflows a float would normalize to zero as well.
        const float length = Length(light.direction);
        if (!(length > 0.0f)) Fail(where + " must not be the zero vector");
        if (!std::isfinite(length)) Fail(where + " is too large to normalize");
      }
      if (const Json* v = Find(entry, "color")) light.color = Vector(*v, Child(at, "color"));
      lights.push_back(light);
    }
    return lights;
  }

  std::vector<ModelSpec> ReadModels(const Json& value, const std::string& path) const {
    if (!value.is_array()) Fail(path + " must be an array");
    if (value.empty()) Fail(path + " must not be empty (a scene needs a model)");
    std::vector<ModelSpec> specs;
    for (size_t i = 0; i < value.size(); ++i) {
      const std::string at = Element(path, i);
      const Json& entry = Object(value[i], at);
      CheckKeys(entry, at, {"file", "transform", "material", "crease_angle_deg"});
      ModelSpec spec;
      const Json* file = Find(entry, "file");
      if (!file) Fail("missing key \"file\" " + Where(at));
      const std::string name = String(*file, Child(at, "file"));
      if (name.empty()) Fail(Child(at, "file") + " must not be empty");
      spec.path = ResolvePath(name);
      spec.options = options_;
      if (const Json* v = Find(entry, "crease_angle_deg")) {
        const std::string where = Child(at, "crease_angle_deg");
        spec.options.crease_angle_deg = Number(*v, where);
        if (spec.options.crease_angle_deg < 0) Fail(where + " must not be negative");
      }
      if (const Json* v = Find(entry, "transform")) {
        spec.transform = ReadTransform(*v, Child(at, "transform"));
      }
      if (const Json* v = Find(entry, "material")) {
        spec.material = ReadMaterial(*v, Child(at, "material"));
      }
      specs.push_back(std::move(spec));
    }
    return specs;
  }

  // Relative model paths are relative to the scene file, so a scene directory can be
  // moved or rendered from anywhere.
  std::string ResolvePath(const std::string& file) const {
    const std::filesystem::path p(file);
    if (p.is_absolute() || base_dir_.empty()) return file;
    return (std::filesystem::path(base_dir_) / p).string();
  }

  Transform ReadTransform(const Json& value, const std::string& path) const {
    CheckKeys(Object(value, path), path, {"scale", "rotate_deg", "translate", "matrix"});
    Transform t;
    if (const Json* v = Find(value, "matrix")) {
      for (const char* key : {"scale", "rotate_deg", "translate"})
        if (Find(value, key)) Fail(path + ": \"matrix\" is the whole transform; \"" + key + "\" cannot go with it");
      const std::string where = Child(path, "matrix");
      if (!v->is_array() || v->size() != 16) Fail(where + " must be an array of 16 finite numbers (row by row)");
      Mat4 m;
      for (int i = 0; i < 16; ++i) {
        const Json& e = (*v)[size_t(i)];
        if (!e.is_number() || !std::isfinite(e.get<double>()))
          Fail(where + " must be an array of 16 finite numbers (row by row)");
        m(i / 4, i % 4) = e.get<float>();
      }
      t.matrix = m;
      return t;
    }
    if (const Json* v = Find(value, "scale")) {
      if (v->is_array()) {
        t.scale = Vector(*v, Child(path, "scale"));
      } else {
        const float s = Number(*v, Child(path, "scale"));
        t.scale = {s, s, s};
      }
    }
    if (const Json* v = Find(value, "rotate_deg")) {
      t.rotate_deg = Vector(*v, Child(path, "rotate_deg"));
    }
    if (const Json* v = Find(value, "translate")) {
      t.translate = Vector(*v, Child(path, "translate"));
    }
    return t;
  }

  Material ReadMaterial(const Json& value, const std::string& path) const {
    CheckKeys(Object(value, path), path, {"ambient", "diffuse", "specular", "shininess"});
    Material m;
    if (const Json* v = Find(value, "ambient")) m.ambient = Vector(*v, Child(path, "ambient"));
    if (const Json* v = Find(value, "diffuse")) m.diffuse = Vector(*v, Child(path, "diffuse"));
    if (const Json* v = Find(value, "specular")) {
      m.specular = Vector(*v, Child(path, "specular"));
    }
    if (const Json* v = Find(value, "shininess")) {
      m.shininess = Number(*v, Child(path, "shininess"));
    }
    return m;
  }

  ShadingOptions ReadShading(const Json& value, const std::string& path) const {
    CheckKeys(Object(value, path), path,
              {"model", "method", "perspective_correct", "adaptive", "specular", "specular_tolerance", "tolerance"});
    ShadingOptions shading;
    if (const Json* v = Find(value, "model")) {
      const std::string where = Child(path, "model");
      const std::string name = String(*v, where);
      const std::optional<ShadingModel> model = ParseShadingModel(name);
      if (!model) Fail(where + " must be flat, gouraud or phong, not \"" + name + "\"");
      shading.model = *model;
    }
    // The method depends on the model; the renderer checks it (SupportedMethods).
    if (const Json* v = Find(value, "method")) shading.method = String(*v, Child(path, "method"));
    if (const Json* v = Find(value, "perspective_correct")) {
      shading.perspective_correct = Bool(*v, Child(path, "perspective_correct"));
    }
    if (const Json* v = Find(value, "adaptive")) shading.adaptive = Bool(*v, Child(path, "adaptive"));
    // The evaluator's name is checked by the renderer (as the method is); the tolerance here.
    if (const Json* v = Find(value, "specular")) shading.specular = String(*v, Child(path, "specular"));
    if (const Json* v = Find(value, "specular_tolerance")) {
      const std::string where = Child(path, "specular_tolerance");
      shading.specular_tolerance = Number(*v, where);
      if (!(shading.specular_tolerance > 0 && shading.specular_tolerance <= 1)) Fail(where + " must be in (0, 1]");
    }
    if (const Json* v = Find(value, "tolerance")) {
      const std::string where = Child(path, "tolerance");
      shading.tolerance = Number(*v, where);
      if (!(shading.tolerance > 0 && shading.tolerance <= 1)) Fail(where + " must be in (0, 1]");
    }
    return shading;
  }

  CullMode ReadCull(const Json& value, const std::string& path) const {
    const std::string name = String(value, path);
    if (name == "back") return CullMode::kBack;
    if (name == "none") return CullMode::kNone;
    Fail(path + " must be \"back\" or \"none\", not \"" + name + "\"");
  }

  std::string source_;
  std::string base_dir_;
  LoadOptions options_;
};

}  // namespace

Scene ParseScene(const std::string& jsonText, const std::string& baseDir, const std::string& source,
                 const LoadOptions& options) {
  Json root;
  try {
    root = Json::parse(jsonText, DuplicateKeyCheck(source));
  } catch (const Json::parse_error& e) {
    throw Error(source + ": " + LineColumn(jsonText, e.byte) + ": " + ParseErrorDetail(e.what()));
  } catch (const Json::out_of_range&) {
    // nlohmann's number overflow (e.g. 1e999), found by fuzz_scene.
    throw Error(source + ": a number is out of range");
  } catch (const Json::exception& e) {
    throw Error(source + ": malformed JSON: " + ParseErrorDetail(e.what()));
  }
  return SceneReader(source, baseDir, options).Read(root);
}

Scene LoadScene(const std::string& path, const LoadOptions& options) {
  const std::string text = io::ReadWholeFile(path);
  return ParseScene(text, std::filesystem::path(path).parent_path().string(), path, options);
}

void AddModel(Scene& scene, Mesh mesh, const Transform& transform, const std::optional<Material>& material,
              const std::string& source) {
  auto add = [&](Mesh part, const Material& m) {
    Model model;
    model.mesh = std::move(part);
    model.transform = transform;
    model.material = m;
    model.source = source;
    scene.models.push_back(std::move(model));
  };
  if (material || mesh.materials.empty()) {
    mesh.materials.clear();
    mesh.triangle_materials.clear();
    if (material) mesh.colors.clear();  // the scene's material is the colour
    add(std::move(mesh), material.value_or(Material{}));
    return;
  }
  for (MaterialPart& part : SplitByMaterial(mesh, Material{})) add(std::move(part.mesh), part.material);
}

namespace {

Scene SceneOfValidMesh(Mesh mesh, const std::string& source) {
  Scene scene;  // automatic camera, one default light, the file's materials or the default
  AddModel(scene, std::move(mesh), Transform{}, std::nullopt, source);
  DrawSidesForAutoView(scene);  // an open mesh seen from behind is not culled away
  return scene;
}

}  // namespace

Scene SceneFromModel(const std::string& path, const LoadOptions& options) {
  return SceneOfValidMesh(LoadModel(path, options), path);  // LoadModel validated it
}

Scene SceneFromMesh(Mesh mesh, const std::string& source) {
  ValidateMesh(mesh, source);
  return SceneOfValidMesh(std::move(mesh), source);
}

}  // namespace fastshade
