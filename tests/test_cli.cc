// The command line as a user meets it: exit status, one error line naming the file and
// the problem, and never a partial or replaced output file on failure.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "fastshade/image.h"
#include "shade/methods.h"

namespace fastshade {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Result {
  int status;
  std::string err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(FASTSHADE_TEST_OUT) / ("cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // Runs the CLI with `args` (shell words), stderr captured; stdout into `out` where given,
  // else discarded.
  Result Run(const std::string& args, std::string* out = nullptr) {
    const fs::path errFile = dir_ / "stderr.txt", outFile = dir_ / "stdout.txt";
    const std::string cmd = std::string(FASTSHADE_CLI) + " " + args + " >" +
                            (out ? outFile.string() : std::string("/dev/null")) + " 2>" +
                            errFile.string();
    const int raw = std::system(cmd.c_str());
    if (out) *out = ReadText(outFile);
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ReadText(errFile)};
  }

  static std::string ReadText(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  static std::string Data(const std::string& rel) { return std::string(FASTSHADE_TEST_DATA) + "/" + rel; }

  // The python3 that imports matplotlib, or empty: Debian's python3-matplotlib is for
  // /usr/bin/python3, and a python3 earlier on PATH (pyenv, a venv) may lack it.
  static std::string PlotPython() {
    for (const std::string python : {"python3", "/usr/bin/python3"})
      if (std::system((python + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0)
        return python;
    return "";
  }

  // One failure: the given status, exactly one line on stderr containing every `parts`.
  void ExpectFailure(const std::string& args, int status, std::initializer_list<std::string> parts) {
    SCOPED_TRACE(args);
    const Result r = Run(args);
    EXPECT_EQ(r.status, status);
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& p : parts) EXPECT_THAT(r.err, HasSubstr(p));
  }

  fs::path dir_;
};

TEST_F(CliTest, RendersAModelToPngAndPpm) {
  const fs::path png = dir_ / "cube.png", ppm = dir_ / "cube.ppm";
  EXPECT_EQ(Run("render " + Data("models/cube.obj") + " -o " + png.string() + " --size 96x64").status, 0);
  const Image a = ReadImage(png.string());
  EXPECT_EQ(a.width, 96);
  EXPECT_EQ(a.height, 64);
  EXPECT_EQ(Run("render " + Data("models/cube.obj") + " -o " + ppm.string() + " --size 96x64").status, 0);
  EXPECT_EQ(ReadImage(ppm.string()).rgb, a.rgb);
  // Something was drawn: not every pixel is the background.
  int differing = 0;
  for (size_t i = 3; i < a.rgb.size(); i += 3) differing += a.rgb[i] != a.rgb[0];
  EXPECT_GT(differing, 500);
}

TEST_F(CliTest, BadModelsFailWithOneLine) {
  const std::string out = " -o " + (dir_ / "out.png").string();
  ExpectFailure("render " + Data("models/does_not_exist.obj") + out, 1, {"does_not_exist.obj"});
  ExpectFailure("render " + Data("bad/model.xyz") + out, 1, {"model.xyz"});
  ExpectFailure("render " + Data("bad/garbage.obj") + out, 1, {"garbage.obj"});
  ExpectFailure("render " + Data("bad/truncated_binary.stl") + out, 1, {"truncated_binary.stl"});
  ExpectFailure("render " + Data("bad/truncated.ply") + out, 1, {"truncated.ply"});
  ExpectFailure("render " + Data("bad/nan.obj") + out, 1, {"nan.obj"});
  ExpectFailure("render " + Data("bad/out_of_range.obj") + out, 1, {"out_of_range.obj"});
  ExpectFailure("render " + Data("bad/empty.obj") + out, 1, {"empty.obj", "no triangles"});
  ExpectFailure("render " + Data("bad/huge_claim.ply") + out, 1, {"huge_claim.ply"});
  EXPECT_FALSE(fs::exists(dir_ / "out.png"));
}

TEST_F(CliTest, BadScenesFailWithOneLine) {
  const fs::path scene = dir_ / "scene.json";
  const std::string out = " -o " + (dir_ / "out.png").string();
  fs::copy_file(Data("models/cube.obj"), dir_ / "cube.obj");
  std::ofstream(scene) << R"({"models": [{"file": "cube.obj"}], "colour": 1})";
  ExpectFailure("render " + scene.string() + out, 1, {"scene.json", "colour"});
  std::ofstream(scene) << R"({"models": [{"file": "cube.obj", "material": {"shininess": "high"}}]})";
  ExpectFailure("render " + scene.string() + out, 1, {"scene.json", "shininess"});
  std::ofstream(scene) << R"({"image": {"width": 0, "height": 10}, "models": [{"file": "cube.obj"}]})";
  ExpectFailure("render " + scene.string() + out, 1, {"width"});
  std::ofstream(scene) << R"({"models": [{"file": "cube.obj"}])";
  ExpectFailure("render " + scene.string() + out, 1, {"scene.json"});
  std::ofstream(scene) << R"({"models": [{"file": "cube.obj"}]})";
  EXPECT_EQ(Run("render " + scene.string() + out).status, 0);
}

TEST_F(CliTest, UsageErrorsExitWithTwo) {
  const std::string model = Data("models/cube.obj") + " -o " + (dir_ / "out.png").string();
  ExpectFailure("render " + model + " --size 0x0", 2, {"--size"});
  ExpectFailure("render " + model + " --size 20000x100", 2, {"--size"});
  ExpectFailure("render " + model + " --size big", 2, {"--size"});
  ExpectFailure("render " + model + " --shading toon", 2, {"toon"});
  ExpectFailure("render " + model + " --method nonsense", 2, {"nonsense"});
  ExpectFailure("render " + model + " --background 1,2", 2, {"--background"});
  ExpectFailure("render " + model + " --threads -1", 2, {"--threads"});
  ExpectFailure("bench " + Data("models/cube.obj") + " --frames 0", 2, {"--frames"});
  ExpectFailure("render " + model + " --crease-angle -3", 2, {"--crease-angle"});
  ExpectFailure("render " + model + " --no-such-flag", 2, {"--no-such-flag"});
  ExpectFailure("render " + model + " --shading phong --method slerp --tolerance 0", 2, {"--tolerance"});
  ExpectFailure("bench " + Data("models/cube.obj") + " --tolerances 1,2", 2, {"--method all"});
  ExpectFailure("bench " + Data("models/cube.obj") + " --shading phong --method all --tolerances 1,x", 2,
                {"--tolerances"});
  ExpectFailure("bench " + Data("models/cube.obj") + " --simd-target NEON", 2, {"--simd-target"});
  ExpectFailure("frobnicate", 2, {"frobnicate"});
  EXPECT_EQ(Run("").status, 2) << "no subcommand: help and a usage status";
  EXPECT_FALSE(fs::exists(dir_ / "out.png"));
}

// Each option's CLI11 validator: a bad value is one line naming the option, exit status 2,
// and no output file.
TEST_F(CliTest, ValidatorsRejectBadValues) {
  const std::string render =
      "render " + Data("models/cube.obj") + " -o " + (dir_ / "out.png").string();
  const std::string bench = "bench " + Data("models/cube.obj") + " --frames 1";
  const std::pair<std::string, std::string> cases[] = {
      {render + " --size 10x", "--size"},
      {render + " --size 64x-4", "--size"},
      {render + " --shading Phong", "--shading"},
      {render + " --background 0.1,0.2", "--background"},
      {render + " --background 0.1,0.2,0.3,0.4", "--background"},
      {render + " --background 0,0,2", "--background"},
      {render + " --background nan,0,0", "--background"},
      {render + " --background clear", "--background"},
      {render + " --samples 3", "--samples"},
      {render + " --samples four", "--samples"},
      {render + " --cull front", "--cull"},
      {render + " --threads many", "--threads"},
      {render + " --crease-angle 181", "--crease-angle"},
      {render + " --crease-angle nan", "--crease-angle"},
      {render + " --tolerance 1.5", "--tolerance"},
      {render + " --specular-tolerance 0", "--specular-tolerance"},
      {render + " --shininess -1", "--shininess"},
      {render + " --max-triangles 0", "--max-triangles"},
      {render + " --view diagonal", "--view"},
      {render + " --up W", "--up"},
      {render + " --elevation 91", "--elevation"},
      {render + " --azimuth nan", "--azimuth"},
      {render + " --zoom 0", "--zoom"},
      {render + " --zoom 1001", "--zoom"},
      {bench + " --threads -2", "--threads"},
      {bench + " --warmup -1", "--warmup"},
      {bench + " --frames x", "--frames"},
      {bench + " --shading phong --method all --tolerances 0", "--tolerances"},
      {bench + " --shading phong --method all --tolerances 1,256", "--tolerances"},
      {"brdf --n 0", "--n"},
      {"brdf --tolerance 2", "--tolerance"},
      {"brdf --bench-ms -1", "--bench-ms"},
      {"brdf --csv --samples", "--csv excludes --samples"},
  };
  for (const auto& [args, option] : cases) ExpectFailure(args, 2, {"fastshade: " + option});
  EXPECT_FALSE(fs::exists(dir_ / "out.png"));
}

// What the validators accept reaches the scene: WIDTHxHEIGHT (either x), R,G,B, the cull
// mode, and a model after the comma-separated options is still the input.
TEST_F(CliTest, ValidatedValuesReachTheScene) {
  const fs::path png = dir_ / "red.png";
  ASSERT_EQ(Run("render --size 48X32 --background 1,0,0 --cull none --shading flat " +
                Data("models/cube.obj") + " -o " + png.string())
                .status,
            0);
  const Image image = ReadImage(png.string());
  EXPECT_EQ(image.width, 48);
  EXPECT_EQ(image.height, 32);
  EXPECT_EQ(image.rgb[0], 255);  // the corner is background
  EXPECT_EQ(image.rgb[1], 0);
  EXPECT_EQ(image.rgb[2], 0);
  std::string out;
  ASSERT_EQ(Run("bench --shading phong --method all --tolerances 2,4 " + Data("models/cube.obj") +
                    " --size 32x32 --frames 1 --warmup 0 --threads 1 --json",
                &out)
                .status,
            0);
  EXPECT_THAT(out, HasSubstr("\"variant\":\"slerp@4\""));
  EXPECT_THAT(out, HasSubstr("cube.obj"));
}

// render anti-aliases with 4 samples unless the scene or --samples says otherwise, and
// --background transparent writes an RGBA PNG (refused, as a usage error, for a PPM).
TEST_F(CliTest, SamplesAndTransparentBackground) {
  const std::string model = Data("models/tetra_nonormals.obj");
  const auto render = [&](const std::string& input, const std::string& options, const std::string& name) {
    const fs::path png = dir_ / name;
    EXPECT_EQ(Run("render " + input + " --size 64x48 " + options + " -o " + png.string()).status, 0) << options;
    return ReadImage(png.string());
  };
  const Image byDefault = render(model, "", "default.png"), four = render(model, "--samples 4", "four.png"),
              one = render(model, "--samples 1", "one.png");
  EXPECT_EQ(byDefault.rgb, four.rgb);
  EXPECT_NE(byDefault.rgb, one.rgb);
  EXPECT_TRUE(byDefault.alpha.empty());
  const fs::path scene = dir_ / "one_sample.json";
  {
    std::ofstream f(scene);
    f << R"({"image": {"samples": 1}, "models": [{"file": ")" << model << R"("}]})";
  }
  EXPECT_EQ(render(scene.string(), "", "scene.png").rgb, render(scene.string(), "--samples 1", "scene1.png").rgb);
  EXPECT_NE(render(scene.string(), "", "scene.png").rgb, render(scene.string(), "--samples 16", "scene16.png").rgb);
  const Image clear = render(model, "--background transparent", "clear.png");
  ASSERT_EQ(clear.alpha.size(), size_t(64 * 48));
  EXPECT_EQ(clear.alpha[0], 0);  // a corner: background
  EXPECT_NE(std::count(clear.alpha.begin(), clear.alpha.end(), uint8_t(255)), 0);
  ExpectFailure("render " + model + " --background transparent -o " + (dir_ / "clear.ppm").string(), 2,
                {"fastshade: -o: ", "PPM has no alpha channel"});
  EXPECT_FALSE(fs::exists(dir_ / "clear.ppm"));
}

// --color paints every model, over the file's and the scene's materials.
TEST_F(CliTest, ColorPaintsEveryModel) {
  const fs::path png = dir_ / "blue.png";
  ASSERT_EQ(Run("render " + Data("models/cube.obj") + " --size 40x30 --samples 1 --color 0.1,0.2,0.9 -o " + png.string())
                .status,
            0);
  const Image image = ReadImage(png.string());
  const uint8_t* centre = image.Pixel(20, 15);
  EXPECT_GT(centre[2], centre[0] + 40) << int(centre[0]) << " " << int(centre[1]) << " " << int(centre[2]);
  ExpectFailure("render " + Data("models/cube.obj") + " --color 2,0,0 -o " + png.string(), 2, {"fastshade: --color"});
}

// The view options move the automatic camera: a scene with its own camera refuses them
// (a usage error naming the option), and a model seen from another side differs.
TEST_F(CliTest, ViewOptionsPlaceTheAutomaticCamera) {
  const fs::path scene = dir_ / "with_camera.json";
  {
    std::ofstream f(scene);
    f << R"({"camera": {"eye": [0, 0, 4]}, "models": [{"file": ")" << Data("models/cube.obj") << R"("}]})";
  }
  ExpectFailure("render " + scene.string() + " --zoom 2 -o " + (dir_ / "x.png").string(), 2,
                {"fastshade: --zoom: ", "sets its own camera"});
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  const std::string model = Data("models/tetra_nonormals.obj");
  const fs::path a = dir_ / "a.png", b = dir_ / "b.png", c = dir_ / "c.png";
  ASSERT_EQ(Run("render " + model + " --size 64x48 -o " + a.string()).status, 0);
  ASSERT_EQ(Run("render " + model + " --size 64x48 --view three-quarter --zoom 1 --up +Y -o " + b.string()).status, 0);
  ASSERT_EQ(Run("render " + model + " --size 64x48 --view back --elevation 10 --up +Z -o " + c.string()).status, 0);
  EXPECT_EQ(ReadImage(a.string()).rgb, ReadImage(b.string()).rgb);  // the defaults, named
  EXPECT_NE(ReadImage(a.string()).rgb, ReadImage(c.string()).rgb);
}

// The plots are drawn by bench/plot_*.py; --plot says so and writes nothing.
TEST_F(CliTest, PlotOptionPointsToTheScripts) {
  const fs::path png = dir_ / "p.png";
  ExpectFailure(
      "bench " + Data("models/cube.obj") + " --shading phong --method all --plot " + png.string(),
      2, {"--plot", "bench/plot_quality_speed.py"});
  ExpectFailure("brdf --plot " + png.string(), 2, {"--plot", "bench/plot_brdf.py"});
  EXPECT_FALSE(fs::exists(png));
}

// A path with a quote and a backslash is escaped in every JSON line bench prints, and each
// line parses back to the same path.
TEST_F(CliTest, BenchJsonEscapesThePath) {
  const fs::path model = dir_ / "a \"quoted\" back\\slash.obj";
  fs::copy_file(Data("models/cube.obj"), model);
  const std::string common =
      " '" + model.string() + "' --size 32x32 --frames 1 --warmup 0 --threads 1 --json";
  for (const std::string& args :
       {"bench" + common, "bench --shading phong --method all" + common}) {
    SCOPED_TRACE(args);
    std::string out;
    ASSERT_EQ(Run(args, &out).status, 0);
    std::istringstream lines(out);
    int count = 0;
    for (std::string line; std::getline(lines, line); ++count) {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      ASSERT_FALSE(j.is_discarded()) << line;
      EXPECT_EQ(j.at("input").get<std::string>(), model.string());
      EXPECT_TRUE(j.at("median_ms").is_number());
      EXPECT_TRUE(j.at("pixels_shaded").is_number_unsigned());
    }
    EXPECT_GE(count, 1);
  }
}

// The methods table of docs/scene-format.md is the registry's: `fastshade methods
// --markdown` prints exactly the block between the markers, and it names every method.
TEST_F(CliTest, MethodsTableInTheDocsIsTheRegistry) {
  std::string table;
  ASSERT_EQ(Run("methods --markdown", &table).status, 0);
  const std::string doc = ReadText(fs::path(FASTSHADE_TEST_DATA) / "../../docs/scene-format.md");
  const std::string begin = "<!-- methods table: generated by `fastshade methods --markdown` -->\n";
  const size_t a = doc.find(begin), b = doc.find("<!-- end of methods table -->");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), table)
      << "docs/scene-format.md: replace the table with the output of `fastshade methods --markdown`";
  std::string plain;
  ASSERT_EQ(Run("methods", &plain).status, 0);
  for (const shade::MethodInfo& m : shade::kMethods) {
    EXPECT_THAT(table, HasSubstr("`" + std::string(m.name) + "`"));
    EXPECT_THAT(plain, HasSubstr(std::string(m.name)));
  }
}

// `fastshade formats`: a comment line, then one line per extension with its reader, the
// own readers' first; `render --help` says where the list is; a format that only assimp
// reads renders; a material member of the wrong type is one warning line, and the picture.
TEST_F(CliTest, FormatsListsEveryExtensionAndItsReader) {
  std::string out;
  const Result r = Run("formats", &out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(out.rfind("# ", 0), 0u) << out;
  for (const std::string line : {"\n.obj       fastshade\n", "\n.ply       fastshade\n", "\n.stl       fastshade\n",
                                 "\n.gltf      fastshade\n", "\n.glb       fastshade\n", "\n.fbx       assimp\n",
                                 "\n.dae       assimp\n", "\n.3ds       assimp\n"}) {
    EXPECT_THAT(out, HasSubstr(line));
  }
  EXPECT_LT(out.find(".glb "), out.find(".fbx "));
  std::string help;
  ASSERT_EQ(Run("render --help", &help).status, 0);
  EXPECT_THAT(help, HasSubstr("fastshade formats"));

  const fs::path png = dir_ / "cube.png";
  const Result dae = Run("render " + Data("models/other/cube.dae") + " --size 64x48 -o " + png.string());
  EXPECT_EQ(dae.status, 0) << dae.err;
  EXPECT_EQ(dae.err, "");
  EXPECT_TRUE(fs::exists(png));

  const Result material =
      Run("render " + Data("models/other/cube_bad_material.gltf") + " --size 64x48 -o " + png.string());
  EXPECT_EQ(material.status, 0) << material.err;
  EXPECT_EQ(std::count(material.err.begin(), material.err.end(), '\n'), 1) << material.err;
  EXPECT_THAT(material.err, HasSubstr("fastshade: warning: " + Data("models/other/cube_bad_material.gltf") +
                                      ": glTF material 0: 'normalTexture.scale' is not a number (ignored)"));
}

// One triangle facing away from the automatic view is drawn, not culled to an empty
// picture (its scene draws both sides).
TEST_F(CliTest, TriangleSeenFromBehindIsNotEmpty) {
  const Result r = Run("render " + Data("models/other/back_triangle.obj") + " --size 64x48 -o " +
                       (dir_ / "t.png").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("nothing visible")));
}

TEST_F(CliTest, UnwritableOutputLeavesNothing) {
  ExpectFailure("render " + Data("models/cube.obj") + " -o " + (dir_ / "missing_dir" / "out.png").string(), 1,
                {"out.png"});
  ExpectFailure("render " + Data("models/cube.obj") + " -o " + (dir_ / "out.gif").string(), 2, {"out.gif"});
  ExpectFailure("render " + Data("models/cube.obj") + " -o " + dir_.string(), 1, {"is a directory"});
  EXPECT_FALSE(fs::exists(dir_ / "out.gif"));
  EXPECT_FALSE(fs::exists(dir_ / "missing_dir"));
}

TEST_F(CliTest, FailureNeverReplacesAnExistingImage) {
  const fs::path out = dir_ / "keep.png";
  std::ofstream(out) << "previous contents";
  ExpectFailure("render " + Data("bad/garbage.obj") + " -o " + out.string(), 1, {"garbage.obj"});
  EXPECT_EQ(ReadText(out), "previous contents");
  // Nothing else (no temporary file) was left in the directory.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.path().filename() != "stderr.txt";
  EXPECT_EQ(files, 1);
}

TEST_F(CliTest, BuiltinSceneAndBenchJson) {
  const fs::path png = dir_ / "builtin.png";
  EXPECT_EQ(Run("render -o " + png.string() + " --size 160x90").status, 0);
  EXPECT_EQ(ReadImage(png.string()).width, 160);
  const fs::path json = dir_ / "bench.json";
  const std::string cmd = std::string(FASTSHADE_CLI) + " bench --size 160x90 --frames 3 --warmup 1 --json --threads 2 > " +
                          json.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string text = ReadText(json);
  EXPECT_THAT(text, HasSubstr("\"median_ms\":"));
  EXPECT_THAT(text, HasSubstr("\"threads\":2"));
  EXPECT_THAT(text, HasSubstr("\"simd_target\":"));
}

// Every Phong method in one run at two tolerances, each image compared with exact's.
TEST_F(CliTest, BenchAllPhongMethods) {
  std::string text;
  const std::string args =
      "bench --size 200x150 --shading phong --method all --tolerances 1,4 --frames 2 --warmup 1 "
      "--threads 2 --json";
  ASSERT_EQ(Run(args, &text).status, 0);
  for (const char* method : {"exact", "fast-rsqrt", "adaptive-normalize", "slerp", "hybrid"})
    EXPECT_THAT(text, HasSubstr("\"method\":\"" + std::string(method) + "\"")) << method;
  EXPECT_THAT(text, HasSubstr("\"psnr_db\":"));
  EXPECT_THAT(text, HasSubstr("\"speedup_vs_fast_rsqrt\":"));
}

// bench/plot_quality_speed.py on the JSON of `bench --method all`, and bench/plot_brdf.py on
// `brdf --samples`: each writes a PNG, and refuses the other command's output in one line.
TEST_F(CliTest, PlotScriptsDrawTheCommandsOutput) {
  const std::string python = PlotPython();
  if (python.empty())
    GTEST_SKIP() << "no python3 with matplotlib (Debian: apt-get install python3-matplotlib)";
  const std::string cli = FASTSHADE_CLI, dir = dir_.string();
  const std::string qsPlot = python + " " FASTSHADE_BENCH_DIR "/plot_quality_speed.py ";
  const std::string brdfPlot = python + " " FASTSHADE_BENCH_DIR "/plot_brdf.py ";
  auto sh = [](const std::string& cmd) { return std::system(cmd.c_str()); };
  const std::string all = dir + "/all.json", samples = dir + "/samples.csv";
  ASSERT_EQ(sh(cli + " bench --size 96x64 --shading phong --method all --tolerances 1,4 " +
               "--frames 1 --warmup 0 --threads 1 --json > " + all),
            0);
  ASSERT_EQ(sh(cli + " brdf --samples --n 100 > " + samples), 0);
  ASSERT_EQ(sh(qsPlot + all + " -o " + dir + "/qs.png"), 0);
  ASSERT_EQ(sh(brdfPlot + samples + " -o " + dir + "/curves.png"), 0);
  const Image qs = ReadImage(dir + "/qs.png"), curves = ReadImage(dir + "/curves.png");
  EXPECT_EQ(qs.width, 1100);
  EXPECT_EQ(qs.height, 720);
  EXPECT_EQ(curves.width, 1420);
  EXPECT_EQ(curves.height, 1660);
  const std::string wrong = " -o " + dir + "/wrong.png 2>" + dir + "/script_stderr.txt";
  EXPECT_NE(sh(brdfPlot + all + wrong), 0);
  EXPECT_THAT(ReadText(dir_ / "script_stderr.txt"), HasSubstr("brdf --samples"));
  EXPECT_NE(sh(qsPlot + samples + wrong), 0);
  EXPECT_THAT(ReadText(dir_ / "script_stderr.txt"), HasSubstr("not a JSON line"));
  EXPECT_FALSE(fs::exists(dir_ / "wrong.png"));
}

// The thumbnailer's side of the freedesktop convention: SIZExSIZE, RGBA, written as PNG
// whatever the output's name (desktops pick names of their own).
TEST_F(CliTest, ThumbnailIsASquareRgbaPngWhateverTheName) {
  const fs::path out = dir_ / "thumb.tmp-by-desktop";
  const Result r = Run("thumbnail -s 64 " + Data("models/cube.obj") + " " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const Image thumb = ReadImage(out.string());
  EXPECT_EQ(thumb.width, 64);
  EXPECT_EQ(thumb.height, 64);
  ASSERT_EQ(thumb.alpha.size(), size_t(64 * 64));
  EXPECT_EQ(thumb.alpha[0], 0);  // a corner: the transparent background
  size_t covered = 0, partial = 0;
  for (uint8_t a : thumb.alpha) {
    covered += a == 255;
    partial += a > 0 && a < 255;
  }
  EXPECT_GT(covered, 64u * 64u / 10);
  EXPECT_GT(partial, 0u);  // anti-aliased
}

TEST_F(CliTest, ThumbnailReadsFileUris) {
  const fs::path spaced = dir_ / "a model%.obj";
  fs::copy_file(Data("models/cube.obj"), spaced);
  const fs::path byPath = dir_ / "path.png", byUri = dir_ / "uri.png";
  ASSERT_EQ(Run("thumbnail -s 32 '" + spaced.string() + "' " + byPath.string()).status, 0);
  // file:///...a%20model%25.obj, as a desktop passes %u.
  std::string uri = "file://";
  for (char c : spaced.string()) uri += c == ' ' ? std::string("%20") : c == '%' ? std::string("%25") : std::string(1, c);
  const Result r = Run("thumbnail -s 32 '" + uri + "' " + byUri.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ReadImage(byUri.string()).rgb, ReadImage(byPath.string()).rgb);
  const std::string out = " " + (dir_ / "never.png").string();
  ExpectFailure("thumbnail file://elsewhere/x.obj" + out, 2, {"file://elsewhere/x.obj", "this machine"});
  ExpectFailure("thumbnail file:///x%2.obj" + out, 2, {"file:///x%2.obj", "hex"});
  ExpectFailure("thumbnail http://example.com/x.stl" + out, 2, {"http://example.com/x.stl", "only file://"});
  ExpectFailure("thumbnail " + Data("bad/truncated_binary.stl") + out, 1, {"truncated_binary.stl"});
  EXPECT_FALSE(fs::exists(dir_ / "never.png"));
}

// STL and 3MF are Z-up unless --up says otherwise; the rest Y-up: the thumbnail of an STL
// is the render with --up +Z (and the thumbnail's crease angle, 60 degrees). A URL of
// another scheme is refused as one.
TEST_F(CliTest, ThumbnailTakesTheUpAxisOfTheFormat) {
  // A tall spike along +Z (a cube would look the same either way up).
  const fs::path spike = dir_ / "spike.stl";
  {
    std::ofstream out(spike);
    const char* v[4] = {"0 0 0", "1 0 0", "0 1 0", "0.3 0.3 3"};
    const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
    out << "solid spike\n";
    for (const auto& f : faces)
      out << " facet normal 0 0 0\n  outer loop\n   vertex " << v[f[0]] << "\n   vertex " << v[f[1]]
          << "\n   vertex " << v[f[2]] << "\n  endloop\n endfacet\n";
    out << "endsolid spike\n";
  }
  const fs::path thumb = dir_ / "thumb.png", zUp = dir_ / "z.png", yUp = dir_ / "y.png";
  ASSERT_EQ(Run("thumbnail -s 48 " + spike.string() + " " + thumb.string()).status, 0);
  const std::string render = "render " + spike.string() +
                             " --size 48x48 --background transparent --samples 4 --view iso --crease-angle 60 -o ";
  ASSERT_EQ(Run(render + zUp.string() + " --up +Z").status, 0);
  ASSERT_EQ(Run(render + yUp.string() + " --up +Y").status, 0);
  EXPECT_EQ(ReadImage(thumb.string()).rgb, ReadImage(zUp.string()).rgb);
  EXPECT_NE(ReadImage(thumb.string()).rgb, ReadImage(yUp.string()).rgb);
  const fs::path thumbY = dir_ / "thumb_y.png";
  ASSERT_EQ(Run("thumbnail -s 48 --up +Y " + spike.string() + " " + thumbY.string()).status, 0);
  EXPECT_EQ(ReadImage(thumbY.string()).rgb, ReadImage(yUp.string()).rgb);
}

// The importers module (assimp, draco; src/io/importers.h) is loaded only for a file that
// needs it: the files that fastshade's own readers read start without it (OBJ, binary
// STL, glTF 2 without draco); PLY and ASCII STL still go through assimp after their
// prechecks.
TEST_F(CliTest, TheImportersLoadOnlyForTheFilesThatNeedThem) {
  auto loadsAssimp = [&](const std::string& model) {
    const Result r = Run("render " + model + " --size 16x16 -o " + (dir_ / "out.png").string());
    EXPECT_EQ(r.status, 0) << r.err;
    // glibc's loader names every object it opens on stderr under LD_DEBUG=files.
    const std::string cmd = "LD_DEBUG=files " + std::string(FASTSHADE_CLI) + " render " + model + " --size 16x16 -o " +
                            (dir_ / "out.png").string() + " 2>&1 | grep -q 'file=.*libassimp'";
    return std::system(cmd.c_str()) == 0;
  };
  for (const char* own : {"models/cube.obj", "models/cube_binary.stl", "models/scene.glb", "models/scene.gltf"})
    EXPECT_FALSE(loadsAssimp(Data(own))) << own;
  for (const char* other : {"models/other/cube.dae", "models/other/cube.3ds", "models/gltf/draco.gltf",
                            "models/cube_ascii.ply", "models/cube_ascii.stl"})
    EXPECT_TRUE(loadsAssimp(Data(other))) << other;
}

// A FIFO (or a device) in place of a model or a scene is refused at once: reading it could
// block forever.
TEST_F(CliTest, FifoInputsAreRefusedNotWaitedOn) {
  for (const std::string name : {"model.obj", "model.stl", "model.fbx", "scene.json"}) {
    const fs::path fifo = dir_ / name;
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    ExpectFailure("render " + fifo.string() + " -o " + (dir_ / "out.png").string(), 1, {name, "not a regular file"});
  }
  EXPECT_FALSE(fs::exists(dir_ / "out.png"));
}

// A box from a file without normals (cube_binary.stl's are all zero) keeps its edges in a
// thumbnail: flat faces, so three colours, one a visible face (the viewer is at
// infinity), make nearly all of its opaque pixels; smooth normals, render's default,
// shade it all over.
TEST_F(CliTest, ThumbnailKeepsTheEdgesOfABox) {
  auto shareOfThreeColours = [](const Image& image) {
    std::map<uint32_t, int> count;
    int opaque = 0;
    for (size_t i = 0; i < image.alpha.size(); ++i)
      if (image.alpha[i] == 255) {
        ++opaque;
        ++count[uint32_t(image.rgb[i * 3]) << 16 | uint32_t(image.rgb[i * 3 + 1]) << 8 | image.rgb[i * 3 + 2]];
      }
    std::vector<int> n;
    for (const auto& [colour, c] : count) n.push_back(c);
    std::sort(n.rbegin(), n.rend());
    n.resize(3, 0);
    return double(n[0] + n[1] + n[2]) / std::max(opaque, 1);
  };
  const fs::path thumb = dir_ / "thumb.png", smooth = dir_ / "smooth.png";
  ASSERT_EQ(Run("thumbnail -s 96 " + Data("models/cube_binary.stl") + " " + thumb.string()).status, 0);
  ASSERT_EQ(Run("render " + Data("models/cube_binary.stl") +
                " --size 96x96 --background transparent --samples 4 --view iso --up +Z -o " + smooth.string())
                .status,
            0);
  EXPECT_GT(shareOfThreeColours(ReadImage(thumb.string())), 0.9);
  EXPECT_LT(shareOfThreeColours(ReadImage(smooth.string())), 0.5);
}

// The time budget: past it, one error line, exit 1 and no file (nor a temporary one).
TEST_F(CliTest, TimeoutExitsWithoutAFile) {
  // A 4096x4096 frame of 4 samples takes far longer than 50 ms on any machine.
  ExpectFailure("thumbnail --timeout 0.05 -s 4096 " + Data("models/cube.obj") + " " + (dir_ / "t.png").string(), 1,
                {"cube.obj", "--timeout 0.05"});
  ExpectFailure("render --timeout 0.05 --size 4096x4096 " + Data("models/cube.obj") + " -o " +
                    (dir_ / "r.png").string(),
                1, {"cube.obj", "--timeout 0.05"});
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) files += entry.path().filename() != "stderr.txt";
  EXPECT_EQ(files, 0u);
  // Within the budget the picture is written as without one.
  EXPECT_EQ(Run("render --timeout 60 --size 32x32 " + Data("models/cube.obj") + " -o " + (dir_ / "ok.png").string())
                .status,
            0);
  EXPECT_TRUE(fs::exists(dir_ / "ok.png"));
  ExpectFailure("render --timeout -1 " + Data("models/cube.obj"), 2, {"--timeout"});
}

// --- batch ---

class BatchTest : public CliTest {
 protected:
  // in/: a/x.obj and b/x.obj (one name in two folders), c.stl, broken.obj, notes.txt (not
  // a model) and sub/deep/d.ply.
  void MakeInputs() {
    in_ = dir_ / "in";
    fs::create_directories(in_ / "a");
    fs::create_directories(in_ / "b");
    fs::create_directories(in_ / "sub" / "deep");
    fs::copy_file(Data("models/cube.obj"), in_ / "a" / "x.obj");
    fs::copy_file(Data("models/tetra_nonormals.obj"), in_ / "b" / "x.obj");
    fs::copy_file(Data("models/cube_binary.stl"), in_ / "c.stl");
    fs::copy_file(Data("bad/garbage.obj"), in_ / "broken.obj");
    fs::copy_file(Data("models/cube_ascii.ply"), in_ / "sub" / "deep" / "d.ply");
    std::ofstream(in_ / "notes.txt") << "not a model\n";
  }

  // The report's lines by input file name relative to in/.
  std::map<std::string, nlohmann::json> Report(const fs::path& path) {
    std::map<std::string, nlohmann::json> lines;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) {
      const nlohmann::json j = nlohmann::json::parse(line);
      lines[fs::path(j["file"].get<std::string>()).lexically_relative(in_).string()] = j;
    }
    return lines;
  }

  fs::path in_;
};

TEST_F(BatchTest, RendersFoldersIntoTheirPathsAndReportsEveryFile) {
  MakeInputs();
  const fs::path out = dir_ / "out", report = dir_ / "report.jsonl";
  const std::string opts = " --size 40x30 --samples 4 -o " + out.string() + " --report " + report.string();
  // Without --recursive only the folder's own model files.
  Result r = Run("batch " + in_.string() + opts);
  EXPECT_EQ(r.status, 1) << r.err;  // broken.obj failed
  EXPECT_EQ(Report(report).size(), 2u);
  fs::remove_all(out);
  r = Run("batch -r " + in_.string() + opts);
  EXPECT_EQ(r.status, 1) << r.err;
  const auto lines = Report(report);
  ASSERT_EQ(lines.size(), 5u);
  for (const char* name : {"a/x.obj", "b/x.obj", "c.stl", "sub/deep/d.ply"}) {
    SCOPED_TRACE(name);
    ASSERT_EQ(lines.count(name), 1u);
    const nlohmann::json& j = lines.at(name);
    EXPECT_EQ(j["status"], "ok");
    EXPECT_TRUE(j["error"].is_null());
    EXPECT_GT(j["ms"].get<double>(), 0.0);
    EXPECT_EQ(j["output"], (out / (std::string(name) + ".png")).string());
    // The same picture as render with the same options.
    const fs::path alone = dir_ / "alone.png";
    ASSERT_EQ(Run("render " + (in_ / name).string() + " --size 40x30 --samples 4 -o " + alone.string()).status, 0);
    EXPECT_EQ(ReadImage(j["output"].get<std::string>()).rgb, ReadImage(alone.string()).rgb);
  }
  ASSERT_EQ(lines.count("broken.obj"), 1u);
  EXPECT_EQ(lines.at("broken.obj")["status"], "failed");
  EXPECT_THAT(lines.at("broken.obj")["error"].get<std::string>(), HasSubstr("broken.obj"));
  EXPECT_FALSE(fs::exists(out / "broken.obj.png"));
  EXPECT_FALSE(fs::exists(out / "notes.txt.png"));
  EXPECT_THAT(r.err, HasSubstr("5 files: 4 rendered, 0 skipped, 1 failed"));
  // Not a terminal: a plain line per file.
  EXPECT_THAT(r.err, HasSubstr("a/x.obj: ok"));
  EXPECT_THAT(r.err, HasSubstr("broken.obj: failed: "));
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  // Every file good: exit 0.
  fs::remove(in_ / "broken.obj");
  EXPECT_EQ(Run("batch -r " + in_.string() + opts).status, 0);
}

TEST_F(BatchTest, SkipExistingRendersOnlyWhatIsNewerThanItsPicture) {
  MakeInputs();
  fs::remove(in_ / "broken.obj");
  const fs::path out = dir_ / "out", report = dir_ / "report.jsonl";
  const std::string cmd = "batch -r " + in_.string() + " --size 24x24 -o " + out.string() + " --report " +
                          report.string() + " --skip-existing";
  ASSERT_EQ(Run(cmd).status, 0);
  for (const auto& [name, j] : Report(report)) EXPECT_EQ(j["status"], "ok") << name;
  const Result again = Run(cmd);
  EXPECT_EQ(again.status, 0);
  for (const auto& [name, j] : Report(report)) EXPECT_EQ(j["status"], "skipped") << name;
  EXPECT_THAT(again.err, HasSubstr("4 files: 0 rendered, 4 skipped, 0 failed"));
  // An input changed after its picture is rendered again.
  fs::last_write_time(in_ / "c.stl", fs::last_write_time(out / "c.stl.png") + std::chrono::seconds(5));
  ASSERT_EQ(Run(cmd).status, 0);
  const auto lines = Report(report);
  EXPECT_EQ(lines.at("c.stl")["status"], "ok");
  EXPECT_EQ(lines.at("a/x.obj")["status"], "skipped");
}

// --shard I/N: the shards of one list are disjoint and together are the whole list.
TEST_F(BatchTest, ShardsSplitTheListWithoutOverlap) {
  MakeInputs();
  std::set<std::string> seen;
  size_t total = 0;
  for (int i = 0; i < 3; ++i) {
    const fs::path report = dir_ / ("shard" + std::to_string(i) + ".jsonl");
    Run("batch -r " + in_.string() + " --size 16x16 -o " + (dir_ / "out").string() + " --report " + report.string() +
        " --shard " + std::to_string(i) + "/3");
    for (const auto& [name, j] : Report(report)) {
      seen.insert(name);
      ++total;
    }
  }
  EXPECT_EQ(total, 5u);
  EXPECT_EQ(seen.size(), 5u);
  ExpectFailure("batch " + in_.string() + " -o " + (dir_ / "out").string() + " --shard 3/3", 2, {"--shard"});
  ExpectFailure("batch " + in_.string() + " -o " + (dir_ / "out").string() + " --shard 1", 2, {"--shard"});
}

TEST_F(BatchTest, ListsAndBadArguments) {
  MakeInputs();
  const fs::path list = dir_ / "list.txt", report = dir_ / "report.jsonl";
  std::ofstream(list) << "# models\n" << (in_ / "c.stl").string() << "\n\n" << (in_ / "a" / "x.obj").string() << "\n";
  const Result r = Run("batch --from-list " + list.string() + " --size 16x16 -o " + (dir_ / "out").string() +
                       " --report " + report.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Report(report).size(), 2u);
  const std::string out = " -o " + (dir_ / "out2").string();
  ExpectFailure("batch" + out, 2, {"no inputs"});
  ExpectFailure("batch " + (dir_ / "missing").string() + out, 1, {"missing", "no such file"});
  ExpectFailure("batch --from-list " + (dir_ / "nolist.txt").string() + out, 1, {"nolist.txt", "--from-list"});
  ExpectFailure("batch " + (in_ / "a").string() + out + " --size 0x3", 2, {"--size"});
  ExpectFailure("batch " + (in_ / "a").string() + out + " --jobs -1", 2, {"--jobs"});
  const fs::path empty = dir_ / "empty";
  fs::create_directories(empty);
  ExpectFailure("batch " + empty.string() + out, 1, {"no model files"});
}

// The progress bar on a terminal (a pseudo-terminal from script(1)): redrawn in place, with
// the count, the rate and the ETA.
TEST_F(BatchTest, DrawsAProgressBarOnATerminal) {
  MakeInputs();
  const fs::path log = dir_ / "tty.txt";
  const std::string cmd = std::string(FASTSHADE_CLI) + " batch -r " + in_.string() + " --size 16x16 -o " +
                          (dir_ / "out").string();
  ASSERT_EQ(std::system(("script -qec '" + cmd + "' " + log.string() + " >/dev/null 2>&1").c_str()) != -1, true);
  const std::string tty = ReadText(log);
  EXPECT_THAT(tty, HasSubstr("\r"));
  EXPECT_THAT(tty, HasSubstr("5/5 files, 1 failed"));
  EXPECT_THAT(tty, HasSubstr("files/s, ETA "));
  EXPECT_THAT(tty, HasSubstr("fastshade: error: "));  // the failure, on a line of its own
  EXPECT_THAT(tty, HasSubstr("broken.obj"));
}

// A file past --timeout is killed with its worker and reported; the files after it are
// rendered by a new worker, and the killed one leaves no file behind.
TEST_F(BatchTest, TimeoutKillsTheFileAndTheRunGoesOn) {
  MakeInputs();
  fs::remove(in_ / "broken.obj");
  // A scene whose frame takes far longer than 3 s on any machine: 8192x8192 pixels of 16
  // samples each; the other files take milliseconds.
  const fs::path slow = in_ / "slow.json";
  std::ofstream(slow) << R"({"image": {"width": 8192, "height": 8192, "samples": 16},
                             "models": [{"file": "c.stl"}]})";
  const fs::path report = dir_ / "report.jsonl", out = dir_ / "out";
  const Result r = Run("batch --jobs 1 --timeout 3 " + slow.string() + " " + in_.string() + " " +
                       (in_ / "a" / "x.obj").string() + " -o " + out.string() + " --report " + report.string());
  EXPECT_EQ(r.status, 1) << r.err;
  const auto lines = Report(report);
  ASSERT_EQ(lines.count("slow.json"), 1u);
  EXPECT_EQ(lines.at("slow.json")["status"], "failed");
  EXPECT_THAT(lines.at("slow.json")["error"].get<std::string>(), HasSubstr("--timeout 3 s"));
  EXPECT_EQ(lines.at("c.stl")["status"], "ok");
  EXPECT_EQ(lines.at("a/x.obj")["status"], "ok");
  for (const auto& entry : fs::recursive_directory_iterator(out))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  EXPECT_FALSE(fs::exists(out / "slow.json.png"));
}

// A worker that dies on a file (a fault inside an importer, here a SIGSEGV sent to it) is
// reported with its signal and replaced: the next file is still rendered.
TEST_F(BatchTest, AWorkerThatDiesIsReportedAndReplaced) {
  MakeInputs();
  const fs::path slow = in_ / "a_slow.json";  // first in the sorted list
  std::ofstream(slow) << R"({"image": {"width": 8192, "height": 8192, "samples": 16},
                             "models": [{"file": "c.stl"}]})";
  const fs::path report = dir_ / "report.jsonl", script = dir_ / "kill_worker.sh";
  // The worker is the batch's child (/proc/PID/task/PID/children); it gets SIGSEGV while it
  // renders the slow scene.
  std::ofstream(script) << FASTSHADE_CLI << " batch --jobs 1 " << slow << " " << (in_ / "c.stl") << " -o "
                        << (dir_ / "out") << " --report " << report << " 2>/dev/null &\n"
                        << "batch=$!\n"
                        << "for i in $(seq 200); do\n"
                        << "  worker=$(cat /proc/$batch/task/$batch/children 2>/dev/null)\n"
                        << "  [ -n \"$worker\" ] && break; sleep 0.02\n"
                        << "done\n"
                        << "sleep 0.3; kill -SEGV $worker; wait $batch\n";
  const int raw = std::system(("bash " + script.string()).c_str());
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 1);
  const auto lines = Report(report);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines.at("a_slow.json")["status"], "failed");
  // SIGSEGV itself, or SIGABRT where a sanitizer's handler catches it and aborts.
  EXPECT_THAT(lines.at("a_slow.json")["error"].get<std::string>(), HasSubstr("the renderer died (signal "));
  EXPECT_EQ(lines.at("c.stl")["status"], "ok");
}

}  // namespace
}  // namespace fastshade
