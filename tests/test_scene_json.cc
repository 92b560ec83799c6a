// Scene files (src/io/scene_json.cc, docs/scene-format.md): defaults, every error with
// its message, model paths, and the models actually loaded through LoadModel.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <tuple>

#include "fastshade/error.h"
#include "fastshade/io.h"
#include "fastshade/scene.h"

namespace fastshade {
namespace {

namespace fs = std::filesystem;

// Two triangles folded 90 degrees along their shared edge (x = 0), no normals in the
// file: whether the edge is smooth depends on the crease angle.
constexpr char kFoldObj[] =
    "v 0 0 0\n"
    "v 0 1 0\n"
    "v 1 0 0\n"
    "v 0 0 1\n"
    "f 1 3 2\n"
    "f 1 2 4\n";

constexpr char kTriangleObj[] =
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 0 1 0\n"
    "f 1 2 3\n";

std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

bool Near(Vec3 a, Vec3 b) {
  return std::fabs(a.x - b.x) < 1e-6f && std::fabs(a.y - b.y) < 1e-6f &&
         std::fabs(a.z - b.z) < 1e-6f;
}

#define EXPECT_VEC3(actual, ex, ey, ez) EXPECT_PRED2(Near, (actual), (Vec3{ex, ey, ez}))

class SceneJsonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string templ = (fs::temp_directory_path() / "fastshade-scene-json-XXXXXX").string();
    ASSERT_NE(::mkdtemp(templ.data()), nullptr);
    dir_ = templ;
    WriteText(dir_ / "tri.obj", kTriangleObj);
    WriteText(dir_ / "sub" / "fold.obj", kFoldObj);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  Scene Parse(const std::string& json, const LoadOptions& options = {}) const {
    return ParseScene(json, dir_.string(), "scene.json", options);
  }
  std::string ParseError(const std::string& json) const {
    return ErrorOf([&] { Parse(json); });
  }
  // A valid scene with one model and `extra` (",key: value...") added at the top level.
  std::string WithModel(const std::string& extra) const {
    return R"({"models": [{"file": "tri.obj"}])" + extra + "}";
  }
  // A scene whose only model entry gets `extra` keys.
  std::string ModelWith(const std::string& extra) const {
    return R"({"models": [{"file": "tri.obj", )" + extra + "}]}";
  }

  fs::path dir_;
};

TEST_F(SceneJsonTest, MinimalSceneUsesTheStructDefaults) {
  const Scene scene = Parse(R"({"models": [{"file": "tri.obj"}]})");
  const Scene defaults;
  EXPECT_EQ(scene.width, defaults.width);
  EXPECT_EQ(scene.height, defaults.height);
  EXPECT_VEC3(scene.background, 0.05f, 0.05f, 0.08f);
  EXPECT_FALSE(scene.camera.has_value());
  EXPECT_VEC3(scene.ambient, 0.1f, 0.1f, 0.1f);
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_VEC3(scene.lights[0].direction, 0.3f, 0.6f, 1.0f);
  EXPECT_VEC3(scene.lights[0].color, 1, 1, 1);
  EXPECT_EQ(scene.shading.model, ShadingModel::kPhong);
  EXPECT_EQ(scene.shading.method, "");
  EXPECT_FALSE(scene.shading.perspective_correct);
  EXPECT_EQ(scene.cull, CullMode::kBack);
  EXPECT_FALSE(scene.two_sided);
  ASSERT_EQ(scene.models.size(), 1u);
  const Model& model = scene.models[0];
  EXPECT_EQ(model.source, (dir_ / "tri.obj").string());
  EXPECT_EQ(model.mesh.TriangleCount(), 1u);
  EXPECT_VEC3(model.transform.scale, 1, 1, 1);
  EXPECT_FALSE(model.transform.matrix.has_value());
  EXPECT_VEC3(model.transform.rotate_deg, 0, 0, 0);
  EXPECT_VEC3(model.transform.translate, 0, 0, 0);
  EXPECT_VEC3(model.material.ambient, 0.8f, 0.6f, 0.5f);
  EXPECT_VEC3(model.material.diffuse, 0.8f, 0.6f, 0.5f);
  EXPECT_VEC3(model.material.specular, 0.5f, 0.5f, 0.5f);
  EXPECT_EQ(model.material.shininess, 64.0f);
}

TEST_F(SceneJsonTest, ScalePerAxisAndMatrix) {
  const Scene scene = Parse(R"({"models": [
      {"file": "tri.obj", "transform": {"scale": [2, 3, 4]}},
      {"file": "tri.obj", "transform": {"matrix": [1, 0, 0, 5,  0, 1, 0, 6,  0, 0, 1, 7,  0, 0, 0, 1]}}]})");
  ASSERT_EQ(scene.models.size(), 2u);
  EXPECT_VEC3(scene.models[0].transform.scale, 2, 3, 4);
  ASSERT_TRUE(scene.models[1].transform.matrix.has_value());
  const Vec3 p = scene.models[1].transform.WorldFromObject().TransformPoint({1, 1, 1});
  EXPECT_VEC3(p, 6, 7, 8);  // row by row: the last column is the translation
  EXPECT_EQ(ParseError(R"({"models": [{"file": "tri.obj", "transform": {"matrix": [1, 0, 0]}}]})"),
            "scene.json: models[0].transform.matrix must be an array of 16 finite numbers (row by row)");
  EXPECT_EQ(ParseError(R"({"models": [{"file": "tri.obj", "transform": {"matrix": [1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1],
                                                                         "scale": 2}}]})"),
            "scene.json: models[0].transform: \"matrix\" is the whole transform; \"scale\" cannot go with it");
}

TEST_F(SceneJsonTest, Projection) {
  EXPECT_EQ(Parse(R"({"models": [{"file": "tri.obj"}]})").projection, Projection::kPerspective);
  EXPECT_EQ(Parse(R"({"projection": "orthographic", "models": [{"file": "tri.obj"}]})").projection,
            Projection::kOrthographic);
  EXPECT_EQ(ParseError(R"({"projection": "fisheye", "models": [{"file": "tri.obj"}]})"),
            "scene.json: projection must be \"perspective\" or \"orthographic\"");
}

TEST_F(SceneJsonTest, TransparentBackgroundAndUnsetSamples) {
  const Scene scene = Parse(R"({"image": {"background": "transparent"}, "models": [{"file": "tri.obj"}]})");
  EXPECT_EQ(scene.background_mode, BackgroundMode::kTransparent);
  EXPECT_FALSE(scene.samples.has_value());  // the caller's default
}

TEST_F(SceneJsonTest, EveryKeyIsRead) {
  const Scene scene = Parse(R"({
    "version": 1,
    "image":   {"width": 640, "height": 480, "background": [0.1, 0.2, 0.3], "samples": 8},
    "camera":  {"eye": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1], "fov_y": 55,
                "near": 0.5, "far": 20},
    "ambient": [0.2, 0.25, 0.3],
    "lights":  [{"direction": [0, 1, 0], "color": [1, 0.5, 0.25]},
                {"direction": [-1, 0, 0], "color": [0, 0, 1]}],
    "models":  [{"file": "tri.obj",
                 "transform": {"scale": 2.5, "rotate_deg": [10, 20, 30], "translate": [4, 5, 6]},
                 "material": {"ambient": [0.1, 0.2, 0.3], "diffuse": [0.4, 0.5, 0.6],
                              "specular": [0.7, 0.8, 0.9], "shininess": 12}},
                {"file": "sub/fold.obj"}],
    "shading": {"model": "gouraud", "method": "lanes", "perspective_correct": true},
    "cull": "none",
    "two_sided": true
  })");
  EXPECT_EQ(scene.width, 640);
  EXPECT_EQ(scene.height, 480);
  EXPECT_VEC3(scene.background, 0.1f, 0.2f, 0.3f);
  EXPECT_EQ(scene.background_mode, BackgroundMode::kOpaque);
  EXPECT_EQ(scene.samples, 8);
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_VEC3(scene.camera->eye, 1, 2, 3);
  EXPECT_VEC3(scene.camera->target, 0, 1, 0);
  EXPECT_VEC3(scene.camera->up, 0, 0, 1);
  EXPECT_EQ(scene.camera->fov_y, 55.0f);
  EXPECT_EQ(scene.camera->near, 0.5f);
  EXPECT_EQ(scene.camera->far, 20.0f);
  EXPECT_VEC3(scene.ambient, 0.2f, 0.25f, 0.3f);
  ASSERT_EQ(scene.lights.size(), 2u);
  EXPECT_VEC3(scene.lights[0].direction, 0, 1, 0);
  EXPECT_VEC3(scene.lights[0].color, 1, 0.5f, 0.25f);
  EXPECT_VEC3(scene.lights[1].direction, -1, 0, 0);
  EXPECT_VEC3(scene.lights[1].color, 0, 0, 1);
  ASSERT_EQ(scene.models.size(), 2u);
  const Model& m = scene.models[0];
  EXPECT_VEC3(m.transform.scale, 2.5f, 2.5f, 2.5f);
  EXPECT_VEC3(m.transform.rotate_deg, 10, 20, 30);
  EXPECT_VEC3(m.transform.translate, 4, 5, 6);
  EXPECT_VEC3(m.material.ambient, 0.1f, 0.2f, 0.3f);
  EXPECT_VEC3(m.material.diffuse, 0.4f, 0.5f, 0.6f);
  EXPECT_VEC3(m.material.specular, 0.7f, 0.8f, 0.9f);
  EXPECT_EQ(m.material.shininess, 12.0f);
  EXPECT_EQ(scene.models[1].source, (dir_ / "sub" / "fold.obj").string());
  EXPECT_EQ(scene.models[1].mesh.TriangleCount(), 2u);
  EXPECT_EQ(scene.shading.model, ShadingModel::kGouraud);
  EXPECT_EQ(scene.shading.method, "lanes");
  EXPECT_TRUE(scene.shading.perspective_correct);
  EXPECT_EQ(scene.cull, CullMode::kNone);
  EXPECT_TRUE(scene.two_sided);
}

TEST_F(SceneJsonTest, PartialObjectsKeepTheOtherDefaults) {
  const Scene scene = Parse(WithModel(R"(, "image": {"height": 100},
      "camera": {"fov_y": 60}, "lights": [{"color": [0.5, 0.5, 0.5]}],
      "shading": {"model": "flat"})"));
  EXPECT_EQ(scene.width, 1280);
  EXPECT_EQ(scene.height, 100);
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_EQ(scene.camera->fov_y, 60.0f);
  EXPECT_VEC3(scene.camera->eye, 0, 0.5f, 3);
  EXPECT_EQ(scene.camera->near, 0.05f);
  EXPECT_EQ(scene.camera->far, 100.0f);
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_VEC3(scene.lights[0].direction, 0.3f, 0.6f, 1.0f);
  EXPECT_VEC3(scene.lights[0].color, 0.5f, 0.5f, 0.5f);
  EXPECT_EQ(scene.shading.model, ShadingModel::kFlat);
  EXPECT_EQ(scene.shading.method, "");
}

TEST_F(SceneJsonTest, EmptyLightsMeansNoLights) {
  EXPECT_TRUE(Parse(WithModel(R"(, "lights": [])")).lights.empty());
}

TEST_F(SceneJsonTest, MissingCameraIsAutomatic) {
  EXPECT_FALSE(Parse(WithModel(R"(, "image": {"width": 10})")).camera.has_value());
  EXPECT_TRUE(Parse(WithModel(R"(, "camera": {})")).camera.has_value());
}

TEST_F(SceneJsonTest, ViewAndUpPlaceTheAutomaticCamera) {
  const Scene scene = Parse(WithModel(R"(, "up": "+Z", "view": {"preset": "top", "azimuth": 10, "zoom": 2})"));
  EXPECT_EQ(scene.up, UpAxis::kPosZ);
  EXPECT_FLOAT_EQ(scene.view.azimuth_deg, 10);   // over the preset
  EXPECT_FLOAT_EQ(scene.view.elevation_deg, 90);  // the preset's
  EXPECT_FLOAT_EQ(scene.view.zoom, 2);
  EXPECT_FALSE(scene.camera.has_value());
  const Scene plain = Parse(WithModel(""));
  EXPECT_EQ(plain.up, UpAxis::kPosY);
  EXPECT_FLOAT_EQ(plain.view.azimuth_deg, 35);
  EXPECT_FLOAT_EQ(plain.view.elevation_deg, 25);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {WithModel(R"(, "camera": {}, "view": {"zoom": 2})"),
       R"("view" places the automatic camera, and the scene sets "camera": keep one)"},
      {WithModel(R"(, "view": {"preset": "diagonal"})"),
       "view.preset must be one of front, back, left, right, top, bottom, iso, three-quarter"},
      {WithModel(R"(, "view": {"roll": 3})"), R"(unknown key "roll" in view)"},
      {WithModel(R"(, "view": {"zoom": "2"})"), "view.zoom must be a number"},
      {WithModel(R"(, "up": "W")"), R"(up must be one of "+X", "-X", "+Y", "-Y", "+Z", "-Z")"},
      {WithModel(R"(, "up": 3)"), "up must be a string"},
  };
  for (const auto& [json, message] : cases) EXPECT_EQ(ParseError(json), "scene.json: " + message) << json;
}

TEST_F(SceneJsonTest, ShadingModelNames) {
  for (const auto& [name, model] :
       std::vector<std::pair<std::string, ShadingModel>>{{"flat", ShadingModel::kFlat},
                                                         {"gouraud", ShadingModel::kGouraud},
                                                         {"phong", ShadingModel::kPhong}}) {
    EXPECT_EQ(Parse(WithModel(R"(, "shading": {"model": ")" + name + R"("})")).shading.model,
              model);
  }
  // The method is free text here; the renderer validates it against the model.
  EXPECT_EQ(Parse(WithModel(R"(, "shading": {"method": "anything"})")).shading.method, "anything");
  EXPECT_FLOAT_EQ(Parse(WithModel(R"(, "shading": {"model": "phong", "method": "hybrid", "tolerance": 0.02})"))
                      .shading.tolerance,
                  0.02f);
  EXPECT_EQ(ParseError(WithModel(R"(, "shading": {"tolerance": 0})")), "scene.json: shading.tolerance must be in (0, 1]");
}

TEST_F(SceneJsonTest, IntegralFloatSizeIsAccepted) {
  const Scene scene = Parse(WithModel(R"(, "image": {"width": 1920.0, "height": 1080})"));
  EXPECT_EQ(scene.width, 1920);
  EXPECT_EQ(scene.height, 1080);
}

TEST_F(SceneJsonTest, UnknownKeysNameKeyAndPlace) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {WithModel(R"(, "colour": 1)"), R"(unknown key "colour" at the top level)"},
      {WithModel(R"(, "lights": [{"colour": [1, 1, 1]}])"), R"(unknown key "colour" in lights[0])"},
      {WithModel(R"(, "lights": [{}, {"dir": [1, 1, 1]}])"), R"(unknown key "dir" in lights[1])"},
      {WithModel(R"(, "image": {"depth": 8})"), R"(unknown key "depth" in image)"},
      {WithModel(R"(, "camera": {"fov": 40})"), R"(unknown key "fov" in camera)"},
      {WithModel(R"(, "shading": {"gamma": 2.2})"), R"(unknown key "gamma" in shading)"},
      {ModelWith(R"("name": "bunny")"), R"(unknown key "name" in models[0])"},
      {ModelWith(R"("transform": {"rotate": [0, 1, 0]})"),
       R"(unknown key "rotate" in models[0].transform)"},
      {ModelWith(R"("material": {"shinyness": 3})"),
       R"(unknown key "shinyness" in models[0].material)"},
  };
  for (const auto& [json, message] : cases) {
    EXPECT_EQ(ParseError(json), "scene.json: " + message) << json;
  }
}

TEST_F(SceneJsonTest, WrongTypesNameTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {ModelWith(R"("material": {"shininess": "64"})"),
       "models[0].material.shininess must be a number"},
      {ModelWith(R"("material": {"diffuse": [1, 1]})"),
       "models[0].material.diffuse must be an array of 3 finite numbers"},
      {ModelWith(R"("material": {"ambient": 0.5})"),
       "models[0].material.ambient must be an array of 3 finite numbers"},
      {ModelWith(R"("material": {"specular": [1, 1, "1"]})"),
       "models[0].material.specular must be an array of 3 finite numbers"},
      {ModelWith(R"("material": {"specular": [1, 1, 1e39]})"),
       "models[0].material.specular must be an array of 3 finite numbers"},
      {ModelWith(R"("material": {"specular": [1, 1, 1, 1]})"),
       "models[0].material.specular must be an array of 3 finite numbers"},
      {ModelWith(R"("material": [])"), "models[0].material must be an object"},
      {ModelWith(R"("transform": {"scale": "twice"})"), "models[0].transform.scale must be a number"},
      {ModelWith(R"("transform": {"scale": [1, 1]})"),
       "models[0].transform.scale must be an array of 3 finite numbers"},
      {ModelWith(R"("transform": {"scale": 1e300})"),
       "models[0].transform.scale must be a finite number"},
      {ModelWith(R"("transform": {"translate": null})"),
       "models[0].transform.translate must be an array of 3 finite numbers"},
      {ModelWith(R"("transform": "identity")"), "models[0].transform must be an object"},
      {ModelWith(R"("crease_angle_deg": "30")"), "models[0].crease_angle_deg must be a number"},
      {ModelWith(R"("crease_angle_deg": -1)"), "models[0].crease_angle_deg must not be negative"},
      {R"({"models": [{"file": 3}]})", "models[0].file must be a string"},
      {R"({"models": [{"file": ""}]})", "models[0].file must not be empty"},
      {R"({"models": ["tri.obj"]})", "models[0] must be an object"},
      {R"({"models": {"file": "tri.obj"}})", "models must be an array"},
      {WithModel(R"(, "image": [640, 480])"), "image must be an object"},
      {WithModel(R"(, "image": {"width": 12.5})"), "image.width must be a positive integer"},
      {WithModel(R"(, "image": {"width": -640})"), "image.width must be a positive integer"},
      {WithModel(R"(, "image": {"width": 0})"), "image.width must be a positive integer"},
      {WithModel(R"(, "image": {"height": "720"})"), "image.height must be a positive integer"},
      {WithModel(R"(, "image": {"height": 3000000000})"),
       "image.height must be a positive integer"},
      {WithModel(R"(, "image": {"background": "black"})"),
       "image.background must be an array of 3 finite numbers or \"transparent\""},
      {WithModel(R"(, "image": {"background": [0, 0]})"), "image.background must be an array of 3 finite numbers"},
      {WithModel(R"(, "image": {"samples": 3})"), "image.samples must be 1, 2, 4, 8 or 16, not 3"},
      {WithModel(R"(, "image": {"samples": "4"})"), "image.samples must be a positive integer"},
      {WithModel(R"(, "camera": null)"), "camera must be an object"},
      {WithModel(R"(, "camera": {"eye": [0, 0]})"),
       "camera.eye must be an array of 3 finite numbers"},
      {WithModel(R"(, "camera": {"target": [0, 0, true]})"),
       "camera.target must be an array of 3 finite numbers"},
      {WithModel(R"(, "camera": {"up": {}})"), "camera.up must be an array of 3 finite numbers"},
      {WithModel(R"(, "camera": {"fov_y": "wide"})"), "camera.fov_y must be a number"},
      {WithModel(R"(, "camera": {"near": true})"), "camera.near must be a number"},
      {WithModel(R"(, "camera": {"far": [100]})"), "camera.far must be a number"},
      {WithModel(R"(, "ambient": 0.1)"), "ambient must be an array of 3 finite numbers"},
      {WithModel(R"(, "lights": {"direction": [0, 1, 0]})"), "lights must be an array"},
      {WithModel(R"(, "lights": [[0, 1, 0]])"), "lights[0] must be an object"},
      {WithModel(R"(, "lights": [{"direction": [0, 0, 0]}])"),
       "lights[0].direction must not be the zero vector"},
      {WithModel(R"(, "lights": [{}, {"direction": [1e-30, 0, 0]}])"),
       "lights[1].direction must not be the zero vector"},
      {WithModel(R"(, "lights": [{"direction": [3e38, 3e38, 0]}])"),
       "lights[0].direction is too large to normalize"},
      {WithModel(R"(, "lights": [{"color": "white"}])"),
       "lights[0].color must be an array of 3 finite numbers"},
      {WithModel(R"(, "shading": "phong")"), "shading must be an object"},
      {WithModel(R"(, "shading": {"model": "toon"})"),
       R"(shading.model must be flat, gouraud or phong, not "toon")"},
      {WithModel(R"(, "shading": {"model": "Phong"})"),
       R"(shading.model must be flat, gouraud or phong, not "Phong")"},
      {WithModel(R"(, "shading": {"model": 2})"), "shading.model must be a string"},
      {WithModel(R"(, "shading": {"method": 3})"), "shading.method must be a string"},
      {WithModel(R"(, "shading": {"perspective_correct": 1})"),
       "shading.perspective_correct must be true or false"},
      {WithModel(R"(, "cull": "front")"), R"(cull must be "back" or "none", not "front")"},
      {WithModel(R"(, "cull": false)"), "cull must be a string"},
      {WithModel(R"(, "two_sided": "yes")"), "two_sided must be true or false"},
  };
  for (const auto& [json, message] : cases) {
    EXPECT_EQ(ParseError(json), "scene.json: " + message) << json;
  }
}

TEST_F(SceneJsonTest, ModelsAreRequired) {
  EXPECT_EQ(ParseError("{}"),
            R"(scene.json: missing key "models" at the top level (a scene needs a model))");
  EXPECT_EQ(ParseError(R"({"models": []})"),
            "scene.json: models must not be empty (a scene needs a model)");
  EXPECT_EQ(ParseError(R"({"models": [{"file": "tri.obj"}, {"material": {}}]})"),
            R"(scene.json: missing key "file" in models[1])");
  EXPECT_EQ(ParseError("[1, 2, 3]"), "scene.json: a scene must be a JSON object");
}

TEST_F(SceneJsonTest, Version) {
  EXPECT_EQ(Parse(WithModel(R"(, "version": 1)")).models.size(), 1u);
  EXPECT_EQ(ParseError(WithModel(R"(, "version": 2)")),
            "scene.json: unsupported version 2 (this fastshade reads version 1)");
  EXPECT_EQ(ParseError(WithModel(R"(, "version": "1")")),
            "scene.json: unsupported version \"1\" (this fastshade reads version 1)");
  EXPECT_EQ(ParseError(WithModel(R"(, "version": 1.5)")),
            "scene.json: unsupported version 1.5 (this fastshade reads version 1)");
}

TEST_F(SceneJsonTest, DuplicateKeysAreErrors) {
  EXPECT_EQ(ParseError(R"({"models": [{"file": "tri.obj"}], "models": []})"),
            R"(scene.json: duplicate key "models" at the top level)");
  EXPECT_EQ(ParseError(WithModel(
                R"(, "lights": [{"color": [1, 1, 1]}, {"color": [1, 1, 1], "color": [0, 0, 0]}])")),
            R"(scene.json: duplicate key "color" in lights[1])");
  EXPECT_EQ(ParseError(ModelWith(R"("material": {"shininess": 1, "shininess": 2})")),
            R"(scene.json: duplicate key "shininess" in models[0].material)");
  // The same key in different objects is fine.
  EXPECT_EQ(Parse(WithModel(R"(, "ambient": [0, 0, 0], "lights": [{"color": [1, 1, 1]},
      {"color": [1, 1, 1]}])"))
                .lights.size(),
            2u);
}

TEST_F(SceneJsonTest, SyntaxErrorsGiveLineAndColumn) {
  // Trailing comma: the '}' on line 3 (column 22) is where the parser gives up.
  const std::string trailing_comma =
      "{\n"
      "  \"models\": [\n"
      "    {\"file\": \"a.obj\",}\n"
      "  ]\n"
      "}\n";
  const std::string message = ParseError(trailing_comma);
  EXPECT_EQ(message.rfind("scene.json: line 3, column 22: syntax error", 0), 0u) << message;

  const std::string bad_literal = "{\"models\": [{\"file\": \"a.obj\"}],\n\"two_sided\": tru}";
  const std::string literal_message = ParseError(bad_literal);
  EXPECT_EQ(literal_message.rfind("scene.json: line 2, column 17: syntax error", 0), 0u)
      << literal_message;

  // End of input: the position is just past the last character.
  const std::string truncated = "{\n  \"models\": [";
  const std::string end_message = ParseError(truncated);
  EXPECT_EQ(end_message.rfind("scene.json: line 2, column 14: syntax error", 0), 0u) << end_message;

  EXPECT_EQ(ParseError("").rfind("scene.json: line 1, column 1: syntax error", 0), 0u);
  // Comments are not JSON.
  EXPECT_EQ(ParseError("// scene\n{}").rfind("scene.json: line 1, column ", 0), 0u);
}

TEST_F(SceneJsonTest, ModelPathsAreRelativeToTheBaseDirectory) {
  const Scene scene = Parse(R"({"models": [{"file": "sub/fold.obj"}, {"file": "tri.obj"}]})");
  ASSERT_EQ(scene.models.size(), 2u);
  EXPECT_EQ(scene.models[0].source, (dir_ / "sub" / "fold.obj").string());
  EXPECT_EQ(scene.models[0].mesh.TriangleCount(), 2u);
  EXPECT_EQ(scene.models[1].mesh.TriangleCount(), 1u);

  // An absolute path ignores the base directory.
  const std::string absolute = (dir_ / "tri.obj").string();
  const Scene abs_scene = ParseScene(R"({"models": [{"file": ")" + absolute + R"("}]})",
                                     "/nonexistent/base", "scene.json");
  EXPECT_EQ(abs_scene.models[0].source, absolute);
  EXPECT_EQ(abs_scene.models[0].mesh.TriangleCount(), 1u);
}

TEST_F(SceneJsonTest, ModelErrorsComeFromTheLoaderAndNameTheModel) {
  const std::string message = ParseError(R"({"models": [{"file": "missing.obj"}]})");
  const std::string path = (dir_ / "missing.obj").string();
  EXPECT_EQ(message.rfind(path, 0), 0u) << message;
}

// Everything is checked before any model is loaded: the error is about the typo, not
// about the missing model file listed first.
TEST_F(SceneJsonTest, WholeFileIsCheckedBeforeLoading) {
  EXPECT_EQ(ParseError(R"({"models": [{"file": "missing.obj"}], "cull": "front"})"),
            R"(scene.json: cull must be "back" or "none", not "front")");
}

TEST_F(SceneJsonTest, CreaseAngleOverridesTheLoadOptions) {
  // Counts distinct normals: a fully smooth fold has averaged normals on the shared edge,
  // a 0 degree crease only the two face normals.
  const auto distinct_normals = [](const Mesh& mesh) {
    std::set<std::tuple<int, int, int>> seen;
    for (const Vec3& n : mesh.normals) {
      seen.insert({int(std::lround(n.x * 1000)), int(std::lround(n.y * 1000)),
                   int(std::lround(n.z * 1000))});
    }
    return seen.size();
  };
  LoadOptions smooth;
  smooth.crease_angle_deg = 180;
  const Scene scene = Parse(R"({"models": [{"file": "sub/fold.obj"},
      {"file": "sub/fold.obj", "crease_angle_deg": 0}]})",
                            smooth);
  ASSERT_EQ(scene.models.size(), 2u);
  EXPECT_GT(distinct_normals(scene.models[0].mesh), 2u);
  EXPECT_EQ(distinct_normals(scene.models[1].mesh), 2u);

  LoadOptions sharp;
  sharp.crease_angle_deg = 0;
  const Scene scene2 = Parse(R"({"models": [{"file": "sub/fold.obj"},
      {"file": "sub/fold.obj", "crease_angle_deg": 180}]})",
                             sharp);
  EXPECT_EQ(distinct_normals(scene2.models[0].mesh), 2u);
  EXPECT_GT(distinct_normals(scene2.models[1].mesh), 2u);
}

TEST_F(SceneJsonTest, LoadSceneResolvesAgainstTheSceneFile) {
  const fs::path scene_path = dir_ / "scenes" / "fold.json";
  WriteText(scene_path, R"({"models": [{"file": "../sub/fold.obj"}], "cull": "none"})");
  const Scene scene = LoadScene(scene_path.string());
  ASSERT_EQ(scene.models.size(), 1u);
  EXPECT_EQ(scene.models[0].source, (dir_ / "scenes" / ".." / "sub" / "fold.obj").string());
  EXPECT_EQ(scene.models[0].mesh.TriangleCount(), 2u);
  EXPECT_EQ(scene.cull, CullMode::kNone);
}

TEST_F(SceneJsonTest, LoadSceneErrorsNameTheSceneFile) {
  const std::string missing = (dir_ / "nope.json").string();
  EXPECT_EQ(ErrorOf([&] { LoadScene(missing); }), missing + ": no such file");
  EXPECT_EQ(ErrorOf([&] { LoadScene(dir_.string()); }), dir_.string() + ": is a directory");
  const fs::path bad = dir_ / "bad.json";
  WriteText(bad, R"({"models": [{"file": "../tri.obj"}], "colour": 1})");
  EXPECT_EQ(ErrorOf([&] { LoadScene(bad.string()); }),
            bad.string() + R"(: unknown key "colour" at the top level)");
}

TEST_F(SceneJsonTest, SceneFromModel) {
  const std::string path = (dir_ / "tri.obj").string();
  const Scene scene = SceneFromModel(path);
  ASSERT_EQ(scene.models.size(), 1u);
  EXPECT_EQ(scene.models[0].source, path);
  EXPECT_EQ(scene.models[0].mesh.TriangleCount(), 1u);
  EXPECT_FALSE(scene.camera.has_value());
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_VEC3(scene.lights[0].direction, 0.3f, 0.6f, 1.0f);
  EXPECT_EQ(scene.models[0].material.shininess, 64.0f);
  EXPECT_EQ(scene.width, 1280);
  const std::string missing = (dir_ / "missing.obj").string();
  EXPECT_EQ(ErrorOf([&] { SceneFromModel(missing); }).rfind(missing, 0), 0u);
}

}  // namespace
}  // namespace fastshade
