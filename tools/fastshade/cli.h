// Shared pieces of the fastshade command line: scene loading with overrides.
#pragma once

#include <cctype>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fastshade/fastshade.h"
#include "fastshade/overrides.h"

namespace fastshade::cli {

// ASCII lower case, for extensions and URI schemes.
inline std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// `fastshade render`'s samples per pixel where neither the scene nor --samples sets them:
// smooth edges by default, at about 4 one-sample frames (docs/PERFORMANCE.md).
inline constexpr int kRenderSamples = 4;

// A command-line usage error (exit status 2), as opposed to a failure (status 1).
using UsageError = fastshade::UsageError;
using SceneOverrides = fastshade::SceneOverrides;

// Fails early on an output path that cannot work: an unknown extension (a usage error,
// where the format comes from it), a directory, or a directory that does not exist.
enum class CheckExtension { kYes, kNo };
void CheckOutputPath(const std::string& output, CheckExtension extension = CheckExtension::kYes);

// A time budget for the whole process (--timeout): past `seconds` it prints one error line
// naming `what` and exits with status 1. Disarm() before writing the output, so that the
// budget never leaves half a file: a file write is short and runs to its end.
class Watchdog {
 public:
  Watchdog(double seconds, std::string what);  // seconds <= 0: no budget
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;
  void Disarm();

 private:
  enum class State { kArmed, kDisarmed, kFired };
  std::string what_;
  double seconds_;
  std::mutex mutex_;
  std::condition_variable wake_;
  State state_ = State::kArmed;
  std::thread thread_;
};

// What to do with a picture in which nothing was drawn (every triangle culled or outside
// the view): write it (and warn), or fail without a file (a thumbnail of nothing is no use).
enum class EmptyPicture { kWrite, kRefuse };

// One input rendered to one image file: `render`, `thumbnail`, and each file of `batch`.
struct RenderJob {
  SceneOverrides scene;
  std::string output;
  std::optional<ImageFormat> format;  // empty: from the output's extension
  int threads = 0;
  bool scalarReference = false;
  EmptyPicture emptyPicture = EmptyPicture::kWrite;
};
struct RenderResult {
  RenderStats stats;
  double msLoad = 0, msRender = 0, msEncode = 0;
  bool adaptive = false;
};
// Throws Error (UsageError for a bad combination of options) and writes nothing on failure.
// `watchdog`, where given, is disarmed just before the file is written.
RenderResult RenderToFile(const RenderJob& job, Watchdog* watchdog = nullptr);
void PrintTimings(const RenderResult& result);  // --timings, on stderr
// The warning for a picture in which nothing was drawn, or empty.
std::string NothingVisibleWarning(const RenderResult& result, const std::string& output);

// A thumbnailer's input: a path, or a file:// URI of this machine (the desktop's %u),
// percent-decoded. A URI of another host is a UsageError.
std::string InputPathFromArgument(const std::string& argument);
// The up axis a model file is drawn with where nothing says: +Z for STL and 3MF (3D
// printing and CAD), +Y for the rest.
UpAxis DefaultUpAxis(const std::string& input);

// fastshade thumbnail: the freedesktop thumbnailer (thumbnail.cc).
inline constexpr float kThumbnailCreaseAngle = 60.0f;
struct ThumbnailOptions {
  std::string input, output;
  int size = 256;
  double timeoutSeconds = 10;
  std::optional<UpAxis> up;
  size_t maxTriangles = LoadOptions{}.max_triangles;
  int threads = 0;
  // Computed normals (files without them) keep edges sharper than this: a box from a CAD
  // or 3D-printing file stays a box, which smooth normals (render's 180) turn into a blob.
  float creaseAngle = kThumbnailCreaseAngle;
};
int RunThumbnail(const ThumbnailOptions& options);

// fastshade batch: many model files to PNGs in worker processes (batch.cc).
struct BatchOptions {
  std::vector<std::string> inputs;  // files and folders
  std::string outDir;
  std::string fromList;  // a file of input paths, one a line ('#' comments)
  bool recursive = false;
  bool skipExisting = false;           // a file whose PNG is not older than it is skipped
  std::string report;                  // JSON lines: file, output, status, error, ms, warnings
  int shardIndex = 0, shardCount = 1;  // --shard I/N: the files i with i % N == I
  int jobs = 0;                        // worker processes; 0: one per CPU
  int threads = 1;                     // render threads of each worker
  double timeoutSeconds = 0;           // per file; 0: none
  SceneOverrides scene;                // every render option but the input
};
int RunBatch(const BatchOptions& options);

// fastshade brdf: the error table of the specular evaluators, or the samples that
// bench/plot_brdf.py plots (brdf.cc).
struct BrdfOptions {
  bool csv = false;
  bool samples = false;  // --samples: the plot's data as CSV instead of the table
  float plotN = 64;      // exponent of the sampled curves
  float tolerance = 1.0f / 255.0f;
  double benchMs = 20;  // time per evaluator for ns_per_eval; 0: skip timing
};
int RunBrdf(const BrdfOptions& options);

// fastshade methods: the registry of shading methods as a table (markdown: the table of
// docs/scene-format.md).
int RunMethods(bool markdown);

// fastshade formats: the model file extensions and the reader of each (formats.cc).
int RunFormats();

// Restricts the dynamic dispatch to the compiled target named `name` (bench --simd-target);
// a usage error for a name this binary lacks or this CPU cannot run.
void SelectSimdTarget(const std::string& name);

// What `bench --method all` adds: the tolerances (intensity, in (0, 1]) at which the
// blocked Phong methods run.
struct BenchAllOptions {
  std::vector<float> tolerances{1.0f / 255.0f};
};

int RunBench(const SceneOverrides& overrides, int threads, int frames, int warmup, bool json, bool scalarReference,
             const BenchAllOptions& all = {});

}  // namespace fastshade::cli
