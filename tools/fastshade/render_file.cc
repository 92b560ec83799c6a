// One input to one image file, as `render`, `thumbnail` and every file of `batch` make it;
// the time budget of a process (--timeout); the thumbnailer's input names.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "cli.h"

namespace fastshade::cli {
namespace {

double MsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// What a frame in which no triangle reached the rasterizer is told as.
std::string NothingVisible(const RenderStats& stats) {
  return "nothing visible: all " + std::to_string(stats.triangles_in) + " triangles were culled or outside the view";
}

}  // namespace

Watchdog::Watchdog(double seconds, std::string what) : what_(std::move(what)), seconds_(seconds) {
  if (seconds <= 0) return;
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds_);
    if (wake_.wait_until(lock, deadline, [this] { return state_ != State::kArmed; })) return;
    // Past the deadline and still armed: nothing is being written (Disarm comes first), so
    // leaving now leaves no file behind.
    state_ = State::kFired;
    std::fprintf(stderr, "fastshade: error: %s: not done within --timeout %g s\n", what_.c_str(), seconds_);
    std::fflush(stderr);
    ::_exit(1);
  });
}

void Watchdog::Disarm() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = State::kDisarmed;
  }
  wake_.notify_all();
  thread_.join();
}

Watchdog::~Watchdog() { Disarm(); }

std::string InputPathFromArgument(const std::string& argument) {
  if (Lower(argument.substr(0, 7)) != "file://") {
    // Another URI scheme (RFC 3986: a letter, then letters, digits, '+', '-' or '.') is
    // not a file name with a colon in it.
    const size_t colon = argument.find("://");
    bool scheme = colon != std::string::npos && colon > 0 && std::isalpha(static_cast<unsigned char>(argument[0]));
    for (size_t i = 0; scheme && i < colon; ++i)
      scheme = std::isalnum(static_cast<unsigned char>(argument[i])) || argument[i] == '+' || argument[i] == '-' ||
               argument[i] == '.';
    if (scheme) throw UsageError("input: " + argument + ": only file:// URIs are read");
    return argument;
  }
  // file://HOST/PATH with HOST empty or localhost (RFC 8089); the path percent-decoded.
  std::string rest = argument.substr(7);
  const size_t slash = rest.find('/');
  const std::string host = slash == std::string::npos ? rest : rest.substr(0, slash);
  if (slash == std::string::npos || !(host.empty() || Lower(host) == "localhost"))
    throw UsageError("input: " + argument + ": only file:// URIs of this machine are read (file:///PATH)");
  std::string path;
  for (size_t i = slash; i < rest.size(); ++i) {
    if (rest[i] == '%') {
      const int hi = i + 2 < rest.size() ? HexDigit(rest[i + 1]) : -1;
      const int lo = hi >= 0 ? HexDigit(rest[i + 2]) : -1;
      if (lo < 0) throw UsageError("input: " + argument + ": a '%' not followed by two hex digits");
      if (hi == 0 && lo == 0) throw UsageError("input: " + argument + ": %00 in a file name");
      path += char(hi * 16 + lo);
      i += 2;
    } else if (rest[i] == '?' || rest[i] == '#') {
      break;  // a query or fragment is not part of the file's name
    } else {
      path += rest[i];
    }
  }
  return path;
}

UpAxis DefaultUpAxis(const std::string& input) {
  const std::string ext = Lower(std::filesystem::path(input).extension().string());
  return ext == ".stl" || ext == ".3mf" ? UpAxis::kPosZ : UpAxis::kPosY;
}

RenderResult RenderToFile(const RenderJob& job, Watchdog* watchdog) {
  RenderResult result;
  const auto t0 = std::chrono::steady_clock::now();
  CheckOutputPath(job.output, job.format ? CheckExtension::kNo : CheckExtension::kYes);
  const ImageFormat format = job.format ? *job.format : ImageFormatFromPath(job.output);
  Scene scene = LoadSceneWithOverrides(job.scene);
  if (!scene.samples) scene.samples = kRenderSamples;
  if (scene.background_mode == BackgroundMode::kTransparent && format == ImageFormat::kPpm)
    throw UsageError("-o: " + job.output + ": PPM has no alpha channel; a transparent background needs .png");
  result.msLoad = MsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  RenderOptions options;
  options.threads = job.threads;
  options.scalar_reference = job.scalarReference;
  const Image image = Render(scene, options, &result.stats);
  result.msRender = MsSince(t1);
  if (job.emptyPicture == EmptyPicture::kRefuse && result.stats.triangles_setup == 0)
    throw Error(job.scene.input + ": " + NothingVisible(result.stats));
  const auto t2 = std::chrono::steady_clock::now();
  if (watchdog) watchdog->Disarm();  // a file is never cut off halfway
  WriteImage(image, job.output, format);
  result.msEncode = MsSince(t2);
  result.adaptive = scene.shading.adaptive;
  return result;
}

void PrintTimings(const RenderResult& r) {
  // render includes starting the worker threads on the first frame; the three stages after
  // it are the frame itself.
  const RenderStats& stats = r.stats;
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  std::fprintf(stderr,
               "load %.2f ms, render %.2f ms (transform %.2f, setup %.2f, raster+shade %.2f), "
               "encode %.2f ms; %llu triangles, %llu pixels shaded; peak memory %.1f MiB\n",
               r.msLoad, r.msRender, stats.ms_transform, stats.ms_setup, stats.ms_raster, r.msEncode,
               static_cast<unsigned long long>(stats.triangles_in),
               static_cast<unsigned long long>(stats.pixels_shaded), double(usage.ru_maxrss) / 1024.0);
  if (r.adaptive)
    std::fprintf(stderr, "adaptive: %llu of %llu triangles set up took the full model (%.1f%%)\n",
                 static_cast<unsigned long long>(stats.triangles_full_model),
                 static_cast<unsigned long long>(stats.triangles_setup),
                 100.0 * double(stats.triangles_full_model) / double(std::max<uint64_t>(1, stats.triangles_setup)));
  if (stats.triangles_split > 0)
    std::fprintf(stderr, "highlight: %llu triangles split into %llu pieces\n",
                 static_cast<unsigned long long>(stats.triangles_split),
                 static_cast<unsigned long long>(stats.highlight_pieces));
}

std::string NothingVisibleWarning(const RenderResult& r, const std::string& output) {
  if (r.stats.triangles_in == 0 || r.stats.triangles_setup > 0) return "";
  return output + ": " + NothingVisible(r.stats);
}

}  // namespace fastshade::cli
