// fastshade: the command line, a thin layer over the library.
//   fastshade render [SCENE.json | MODEL] [-o out.png] [overrides]
//   fastshade thumbnail [-s SIZE] INPUT OUTPUT
//   fastshade batch  INPUTS... -o OUTDIR [--recursive] [--report FILE] [overrides]
//   fastshade bench  [SCENE.json | MODEL] [--frames N] [--json] [overrides]
//   fastshade brdf   [--csv | --samples [--n N]]
//   fastshade methods [--markdown]
//   fastshade formats
// Every option's range or set is checked by its CLI11 validator, so that a bad value is a
// parse error: one line, exit status 2, before any work.
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include "cli.h"
#include "geometry/auto_view.h"
#include "shade/specular.h"

namespace fastshade::cli {

void CheckOutputPath(const std::string& output, CheckExtension extension) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path path(output);
  if (fs::is_directory(path, ec)) throw Error(output + ": is a directory");
  if (extension == CheckExtension::kYes) try {
      ImageFormatFromPath(output);
    } catch (const Error& e) {
      throw UsageError(std::string("-o: ") + e.what());
    }
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(dir, ec))
    throw Error(output + ": cannot write: directory '" + dir.string() + "' does not exist");
}

}  // namespace fastshade::cli

namespace {

using namespace fastshade;

// A CLI11 check with its rule in words: CLI::Range's own message prints the bounds with
// std::to_string (for NonNegativeNumber all 309 digits of DBL_MAX), and NaN passes its
// comparisons.
CLI::Validator Rule(const CLI::Validator& check, const std::string& rule) {
  return CLI::Validator(
      [check, rule](std::string& input) {
        if (std::isnan(std::strtod(input.c_str(), nullptr)) || !check(std::string(input)).empty())
          return rule + ", got '" + input + "'";
        return std::string();
      },
      "");
}

// In (0, 1] as a float: a positive value that rounds to a float 0 is refused too.
const CLI::Range kUnitInterval(std::numeric_limits<float>::min(), 1.0f);

// WIDTHxHEIGHT (or X), each side in [1, kMaxImageSide]: sets the sides and returns an empty
// string, or returns what is wrong.
std::string ParseImageSize(const std::string& text, int* width, int* height) {
  const std::string_view all(text);
  auto side = [](std::string_view digits, int* out) {
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), *out);
    return ec == std::errc() && end == digits.data() + digits.size();
  };
  const size_t x = all.find_first_of("xX");
  if (x == std::string_view::npos || !side(all.substr(0, x), width) || !side(all.substr(x + 1), height))
    return "expected WIDTHxHEIGHT, got '" + text + "'";
  if (*width < 1 || *height < 1 || *width > kMaxImageSide || *height > kMaxImageSide)
    return text + " is out of range (1 to " + std::to_string(kMaxImageSide) + " per side)";
  return "";
}

// The shading models' names for messages; what --shading accepts is ParseShadingModel's
// decision.
std::string ShadingModelNames() {
  std::string names;
  for (ShadingModel m : {ShadingModel::kFlat, ShadingModel::kGouraud, ShadingModel::kPhong})
    names += (names.empty() ? "" : ", ") + std::string(ToString(m));
  return names;
}

// "transparent" or R,G,B with each value in [0, 1]: sets o's background and returns an
// empty string, or returns what is wrong.
std::string ParseBackground(const std::string& text, cli::SceneOverrides* o) {
  if (text == "transparent") {
    o->backgroundMode = BackgroundMode::kTransparent;
    return "";
  }
  std::vector<float> values;
  size_t start = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const float v = std::strtof(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !(v >= 0.0f && v <= 1.0f))
      return "expected R,G,B with values in [0, 1] or transparent, got '" + text + "'";
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() != 3) return "expected R,G,B with values in [0, 1] or transparent, got '" + text + "'";
  o->background = values;
  o->backgroundMode = BackgroundMode::kOpaque;
  return "";
}

// --up's names, for render, bench, batch and thumbnail.
CLI::Validator UpAxisRule() {
  return CLI::Validator(
      [](std::string& name) {
        return ParseUpAxis(name) ? std::string() : "expected +X, -X, +Y, -Y, +Z or -Z, got '" + name + "'";
      },
      "");
}

const std::map<std::string, CullMode> kCullModes{{"back", CullMode::kBack}, {"none", CullMode::kNone}};

// Whether the command takes the one input of SceneOverrides as its argument (batch takes
// many, of its own).
enum class InputArgument { kOne, kNone };

void AddSceneOptions(CLI::App* cmd, cli::SceneOverrides* o, InputArgument input = InputArgument::kOne) {
  if (input == InputArgument::kOne)
    cmd->add_option("input", o->input,
                    "Scene file (.json) or model file (.obj .ply .stl .gltf .glb .fbx .dae .3ds ..., every "
                    "format assimp imports: `fastshade formats` lists them); none: the built-in teapot scene");
  cmd->add_option_function<std::string>(
         "--size", [o](const std::string& text) { ParseImageSize(text, &o->width, &o->height); },
         "Image size WIDTHxHEIGHT")
      ->type_name("WIDTHxHEIGHT")
      ->check(CLI::Validator(
          [](std::string& text) {
            int w = 0, h = 0;
            return ParseImageSize(text, &w, &h);
          },
          ""));
  const std::string models = ShadingModelNames();
  cmd->add_option_function<std::string>(
         "--shading", [o](const std::string& name) { o->shading = ParseShadingModel(name); },
         "Shading model: " + models)
      ->check(CLI::Validator(
          [models](std::string& name) {
            return ParseShadingModel(name) ? std::string() : "expected one of " + models + ", got '" + name + "'";
          },
          ""));
  cmd->add_option("--method", o->method,
                  "Method of the shading model (`fastshade methods` lists them); bench: all for every method");
  cmd->add_option("--shininess", o->shininess, "Specular exponent for every material")
      ->check(Rule(CLI::NonNegativeNumber, "must be 0 or more"));
  cmd->add_option("--specular", o->specular,
                  "Specular power evaluator: exact, cosk, schlick, schlick-k, poly2, poly3, lyon (NAME:PARAM "
                  "fixes k or j, e.g. cosk:3, lyon:7) or auto (docs/SPECULAR.md)");
  cmd->add_option("--specular-tolerance", o->specularTolerance,
                  "Max abs error of the specular power for auto and a NAME without parameter, in (0, 1] "
                  "(default 1/255)")
      ->check(Rule(kUnitInterval, "must be in (0, 1]"));
  cmd->add_option("--tolerance", o->tolerance,
                  "Max intensity error an accelerated Phong method (adaptive-normalize, slerp, "
                  "hybrid) may add against exact, in (0, 1] (default 1/255; docs/PHONG.md)")
      ->check(Rule(kUnitInterval, "must be in (0, 1]"));
  // One argument, split at the commas here: a model after it stays the input.
  cmd->add_option_function<std::string>(
         "--background", [o](const std::string& text) { ParseBackground(text, o); },
         "Background colour R,G,B in [0, 1], or transparent (an RGBA PNG, coverage as alpha)")
      ->type_name("R,G,B|transparent")
      ->check(CLI::Validator(
          [](std::string& text) {
            cli::SceneOverrides scratch;
            return ParseBackground(text, &scratch);
          },
          ""));
  cmd->add_option("--color", o->color,
                  "Colour R,G,B in [0, 1] of every model (ambient and diffuse), over the file's and the scene's")
      ->delimiter(',')
      ->expected(3)
      ->allow_extra_args(false)
      ->check(Rule(CLI::Range(0.0, 1.0), "values must be in [0, 1]"));
  cmd->add_option("--samples", o->samples,
                  "Samples per pixel for anti-aliasing: 1, 2, 4, 8 or 16 (render's default 4; bench's: the "
                  "scene's, else 1)")
      ->check(CLI::IsMember({1, 2, 4, 8, 16}));
  cmd->add_option_function<std::string>(
         "--cull", [o](const std::string& name) { o->cull = kCullModes.at(name); }, "Face culling")
      ->check(CLI::IsMember(kCullModes));
  cmd->add_flag("--two-sided", o->twoSided, "Light back faces with flipped normals");
  cmd->add_flag("--perspective-correct", o->perspectiveCorrect, "Interpolate perspective-correctly");
  cmd->add_flag("--orthographic", o->orthographic,
                "Orthographic projection (parallel view of what the camera frames at its target)");
  cmd->add_flag("--adaptive", o->adaptive,
                "Adaptive shading: the diffuse-only model where no highlight can show (at most 1 level off; "
                "docs/HIGHLIGHTS.md)");
  std::string views;
  for (const char* const* v = ViewPresetNames(); *v; ++v) views += std::string(views.empty() ? "" : ", ") + *v;
  cmd->add_option_function<std::string>(
         "--up", [o](const std::string& name) { o->up = ParseUpAxis(name); },
         "The models' up axis, +X -X +Y -Y +Z -Z (default +Y; +Z for most STL and 3MF files)")
      ->check(UpAxisRule());
  cmd->add_option("--view", o->view, "Where the automatic camera stands: " + views + " (default three-quarter)")
      ->check(CLI::Validator(
          [views](std::string& name) {
            return ParseViewPreset(name) ? std::string() : "expected one of " + views + ", got '" + name + "'";
          },
          ""));
  cmd->add_option("--azimuth", o->azimuth,
                  "Degrees around the up axis from the front toward the right (over --view; default 35)")
      ->check(Rule(CLI::Range(-1e6, 1e6), "must be a number of degrees"));
  cmd->add_option("--elevation", o->elevation, "Degrees above the horizontal, in [-90, 90] (over --view; default 25)")
      ->check(Rule(CLI::Range(-90.0, 90.0), "must be in [-90, 90] degrees"));
  cmd->add_option("--zoom", o->zoom, "Bring the automatic camera closer by this factor, in (0, 1000] (default 1)")
      ->check(Rule(CLI::Range(std::numeric_limits<float>::min(), kMaxZoom), "must be in (0, 1000]"));
  cmd->add_option("--crease-angle", o->creaseAngle,
                  "Crease angle in degrees for computed normals (default 180: smooth)")
      ->check(Rule(CLI::Range(0.0, 180.0), "must be in [0, 180] degrees"));
  cmd->add_option("--max-triangles", o->maxTriangles,
                  "Refuse models with more triangles than this, in all (default 50000000)")
      ->check(Rule(CLI::PositiveNumber, "must be at least 1"));
  cmd->add_option("--max-face-vertices", o->maxFaceVertices,
                  "Refuse PLY and OBJ faces with more corners than this (default " +
                      std::to_string(LoadOptions{}.max_face_vertices) + ")")
      ->check(Rule(CLI::Range(size_t{3}, size_t{1} << 31), "must be at least 3"));
}

// The plots are drawn by bench/plot_*.py from what the commands print, so that the binary
// needs no Python (README.md); `--plot` is kept only so that using it names the script.
void AddRemovedPlot(CLI::App* cmd, const std::string& instead) {
  cmd->add_option_function<std::string>(
         "--plot", [](const std::string&) {}, "Removed: " + instead)
      ->check(CLI::Validator([instead](std::string&) { return "removed: " + instead; }, ""));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fastshade: shaded images of 3D models on the CPU"};
  app.set_version_flag("--version", "fastshade 0.1.0");
  app.require_subcommand(0, 1);

  const CLI::Validator threadCount = Rule(CLI::NonNegativeNumber, "must be 0 (all cores) or more");

  cli::SceneOverrides renderOpts;
  std::string output = "fastshade.png";
  int renderThreads = 0;
  bool timings = false, renderScalar = false;
  CLI::App* render = app.add_subcommand("render", "Render a scene or model to an image (PNG or PPM)");
  AddSceneOptions(render, &renderOpts);
  render->add_option("-o,--output", output, "Output image (.png or .ppm)");
  render->add_option("--threads", renderThreads, "Worker threads (default 0: all cores)")->check(threadCount);
  render->add_flag("--timings", timings, "Print load, render and encode times to stderr");
  render->add_flag("--scalar-reference", renderScalar, "Use the scalar reference kernels instead of SIMD");
  double renderTimeout = 0;
  render
      ->add_option("--timeout", renderTimeout,
                   "Give up after this many seconds: exit 1, no output file (default 0: no limit)")
      ->check(Rule(CLI::NonNegativeNumber, "must be 0 (no limit) or more seconds"));

  cli::ThumbnailOptions thumbOpts;
  CLI::App* thumbnail = app.add_subcommand(
      "thumbnail",
      "Desktop thumbnail (freedesktop: Exec=fastshade thumbnail -s %s %i %o): a SIZExSIZE PNG, transparent "
      "background, anti-aliased, iso view, +Z up for STL and 3MF, edges over 60 degrees kept");
  thumbnail->add_option("input", thumbOpts.input, "Model file, scene file or file:// URI")->required();
  thumbnail->add_option("output", thumbOpts.output, "Output PNG (written as PNG whatever its extension)")->required();
  thumbnail->add_option("-s,--size", thumbOpts.size, "Side of the square thumbnail in pixels (default 256)")
      ->check(Rule(CLI::Range(1, kMaxImageSide), "must be in [1, " + std::to_string(kMaxImageSide) + "]"));
  thumbnail
      ->add_option("--timeout", thumbOpts.timeoutSeconds,
                   "Give up after this many seconds: exit 1, no output file (default 10; 0: no limit)")
      ->check(Rule(CLI::NonNegativeNumber, "must be 0 (no limit) or more seconds"));
  thumbnail
      ->add_option_function<std::string>(
          "--up", [&thumbOpts](const std::string& name) { thumbOpts.up = ParseUpAxis(name); },
          "The model's up axis (default +Z for STL and 3MF, +Y otherwise)")
      ->check(UpAxisRule());
  thumbnail->add_option("--max-triangles", thumbOpts.maxTriangles, "Refuse models with more triangles than this")
      ->check(Rule(CLI::PositiveNumber, "must be at least 1"));
  thumbnail->add_option("--threads", thumbOpts.threads, "Worker threads (default 0: all cores)")->check(threadCount);
  thumbnail
      ->add_option("--crease-angle", thumbOpts.creaseAngle,
                   "Crease angle in degrees for computed normals (default 60: a box keeps its edges)")
      ->check(Rule(CLI::Range(0.0, 180.0), "must be in [0, 180] degrees"));

  cli::BatchOptions batchOpts;
  CLI::App* batch = app.add_subcommand(
      "batch", "Render many model files to PNGs in parallel: OUTDIR/<path below the inputs' common folder>.png");
  batch->add_option("inputs", batchOpts.inputs, "Model files and folders (a folder: its model files)");
  batch->add_option("-o,--output-dir", batchOpts.outDir, "Folder for the PNGs (created)")->required();
  batch->add_option("--from-list", batchOpts.fromList, "Also render the files listed in FILE, one a line");
  batch->add_flag("-r,--recursive", batchOpts.recursive, "Walk the folders' subfolders too");
  batch->add_flag("--skip-existing", batchOpts.skipExisting, "Skip a file whose PNG exists and is not older");
  batch->add_option("--report", batchOpts.report,
                    "Write a JSON line per file: file, output, status (ok, skipped, failed), error, ms, warnings");
  batch
      ->add_option_function<std::string>(
          "--shard",
          [&batchOpts](const std::string& text) {
            std::sscanf(text.c_str(), "%d/%d", &batchOpts.shardIndex, &batchOpts.shardCount);
          },
          "Render only every N-th file, from the I-th (0 <= I < N): a job array's task I of N")
      ->type_name("I/N")
      ->check(CLI::Validator(
          [](std::string& text) {
            int i = -1, n = 0;
            char end = 0;
            if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &end) != 2 || n < 1 || i < 0 || i >= n)
              return "expected I/N with 0 <= I < N, got '" + text + "'";
            return std::string();
          },
          ""));
  batch->add_option("-j,--jobs", batchOpts.jobs, "Files rendered at once, each by a process (default 0: one per CPU)")
      ->check(threadCount);
  batch->add_option("--threads", batchOpts.threads, "Render threads per file (default 1; 0: all cores)")
      ->check(threadCount);
  batch
      ->add_option("--timeout", batchOpts.timeoutSeconds,
                   "Give up on a file after this many seconds: reported failed, no PNG (default 0: no limit)")
      ->check(Rule(CLI::NonNegativeNumber, "must be 0 (no limit) or more seconds"));
  AddSceneOptions(batch, &batchOpts.scene, InputArgument::kNone);

  cli::SceneOverrides benchOpts;
  int benchThreads = 0, frames = 20, warmup = 2;
  bool json = false, benchScalar = false;
  std::string benchTarget;
  std::vector<float> benchLevels;
  cli::BenchAllOptions benchAll;
  CLI::App* bench = app.add_subcommand("bench", "Render repeatedly and report frame time and throughput");
  AddSceneOptions(bench, &benchOpts);
  bench->add_option("--threads", benchThreads, "Worker threads (default 0: all cores)")->check(threadCount);
  bench->add_option("--frames", frames, "Timed frames (default 20)")
      ->check(Rule(CLI::PositiveNumber, "must be at least 1"));
  bench->add_option("--warmup", warmup, "Untimed frames first (default 2)")
      ->check(Rule(CLI::NonNegativeNumber, "must be 0 or more"));
  bench->add_flag("--json", json, "Machine-readable output (one JSON object per line)");
  bench->add_flag("--scalar-reference", benchScalar, "Use the scalar reference kernels instead of SIMD");
  bench
      ->add_option("--tolerances", benchLevels,
                   "With --method all: run the accelerated Phong methods at each of these "
                   "tolerances, in 8-bit levels (e.g. 1,2,4,8; default: --tolerance)")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->type_name("LEVELS")
      ->check(Rule(CLI::Range(std::numeric_limits<float>::min(), 255.0f), "levels must be in (0, 255]"));
  AddRemovedPlot(bench,
                 "bench/plot_quality_speed.py draws the quality-speed plot from --json: fastshade bench ... "
                 "--method all --json > qs.json; python3 bench/plot_quality_speed.py qs.json -o qs.png");
  bench->add_option(
      "--simd-target", benchTarget,
      "Run the SIMD kernels of this target (AVX3, AVX2, SSE4, SSSE3, SCALAR; default: the best this CPU runs)");

  cli::BrdfOptions brdfOpts;
  CLI::App* brdf =
      app.add_subcommand("brdf", "Error table of the specular power evaluators, and the samples of its plots");
  CLI::Option* csv = brdf->add_flag("--csv", brdfOpts.csv, "Print the table as CSV");
  brdf->add_flag("--samples", brdfOpts.samples,
                 "Print, as CSV, the curves at --n and the max error against n that "
                 "bench/plot_brdf.py plots")
      ->excludes(csv);
  AddRemovedPlot(brdf,
                 "bench/plot_brdf.py draws the plots from --samples: fastshade brdf --samples --n 64 > "
                 "samples.csv; python3 bench/plot_brdf.py samples.csv -o plot.png");
  brdf->add_option("--n", brdfOpts.plotN, "Exponent of the sampled curves (default 64)")
      ->check(Rule(CLI::PositiveNumber, "must be more than 0"));
  brdf->add_option("--tolerance", brdfOpts.tolerance, "Tolerance for the parameter choices shown (default 1/255)")
      ->check(Rule(CLI::Range(1e-6, 1.0), "must be in [1e-6, 1]"));
  brdf->add_option("--bench-ms", brdfOpts.benchMs, "Time spent timing each evaluator (ms; 0: no timing)")
      ->check(Rule(CLI::NonNegativeNumber, "must be 0 or more"));

  bool methodsMarkdown = false;
  CLI::App* methods = app.add_subcommand("methods", "List the shading methods of every shading model (--method)");
  methods->add_flag("--markdown", methodsMarkdown, "As the markdown table of docs/scene-format.md");

  CLI::App* formats =
      app.add_subcommand("formats", "List the model file extensions render takes and which reader takes each");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, in the same form as every other error.
    std::fprintf(stderr, "fastshade: %s (see fastshade --help)\n", e.what());
    return 2;
  }
  if (!*render && !*thumbnail && !*batch && !*bench && !*brdf && !*methods && !*formats) {
    std::fprintf(stderr, "%s", app.help().c_str());
    return 2;
  }

  try {
    if (*brdf) return cli::RunBrdf(brdfOpts);
    if (*methods) return cli::RunMethods(methodsMarkdown);
    if (*formats) return cli::RunFormats();
    if (*bench && !benchTarget.empty()) cli::SelectSimdTarget(benchTarget);
    if (*bench) {
      benchAll.tolerances = {benchOpts.tolerance.value_or(1.0f / 255.0f)};
      if (!benchLevels.empty()) {
        benchAll.tolerances.clear();
        for (float levels : benchLevels) benchAll.tolerances.push_back(levels / 255.0f);
      }
      if (!benchLevels.empty() && benchOpts.method != "all") throw cli::UsageError("--tolerances needs --method all");
      return cli::RunBench(benchOpts, benchThreads, frames, warmup, json, benchScalar, benchAll);
    }
    if (*batch) return cli::RunBatch(batchOpts);  // before any thread starts: it forks its workers
    // The worker threads start on a thread of their own while this one checks the output
    // path and begins the load, so that the load's first parallel step need not wait for
    // them. (Where no thread can be started, the load's first parallel step starts them.)
    struct Starter {
      std::thread thread;
      Starter() {
        try {
          thread = std::thread(StartWorkerThreads);
        } catch (const std::system_error&) {
        }
      }
      ~Starter() {
        if (thread.joinable()) thread.join();
      }
    } startThreads;
    if (*thumbnail) return cli::RunThumbnail(thumbOpts);
    cli::Watchdog watchdog(renderTimeout, renderOpts.input.empty() ? "the built-in scene" : renderOpts.input);
    cli::RenderJob job;
    job.scene = renderOpts;
    job.output = output;
    job.threads = renderThreads;
    job.scalarReference = renderScalar;
    const cli::RenderResult result = cli::RenderToFile(job, &watchdog);
    const std::string nothing = cli::NothingVisibleWarning(result, output);
    if (!nothing.empty()) std::fprintf(stderr, "fastshade: warning: %s\n", nothing.c_str());
    if (timings) cli::PrintTimings(result);
    return 0;
  } catch (const cli::UsageError& e) {
    std::fprintf(stderr, "fastshade: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    // Not every exception is an Error (std::bad_alloc, a filesystem error naming a
    // path): escape its message the same way, so the error stays one line.
    std::fprintf(stderr, "fastshade: error: %s\n", detail::EscapeControlCharacters(e.what()).c_str());
    return 1;
  }
}
