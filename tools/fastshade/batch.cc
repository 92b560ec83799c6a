// fastshade batch: folders and lists of models to PNGs, many files at once.
//
// The files are rendered by worker processes forked from this one before it starts any
// thread (so a fork copies no half-held lock): each worker takes one file at a time over a
// pipe and answers with one JSON line. A worker that crashes (a fault in a third-party
// importer on a hostile file) or runs past --timeout is killed and replaced; its file is
// reported failed and the run goes on. This process only hands out files, reads the
// answers, draws the progress and writes the report.
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli.h"

namespace fastshade::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BatchFile {
  fs::path input;   // absolute, lexically normal
  fs::path output;  // OUTDIR / (input relative to the inputs' common folder) + ".png"
};

enum class Status { kOk, kSkipped, kFailed };

const char* ToString(Status s) { return s == Status::kOk ? "ok" : s == Status::kSkipped ? "skipped" : "failed"; }

// A model file of a directory walk: an extension LoadModel takes (".mesh.xml" included).
class ModelExtensions {
 public:
  ModelExtensions() {
    for (const ModelFormat& f : ModelFormats()) extensions_.push_back(f.extension);
  }
  bool Matches(const fs::path& path) const {
    const std::string name = Lower(path.filename().string());
    for (const std::string& ext : extensions_)
      if (name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0) return true;
    return false;
  }

 private:
  std::vector<std::string> extensions_;
};

// The files of the inputs: a directory's model files (with `recursive`, its folders' too),
// a file as it is. Missing inputs and unreadable folders are usage problems, found before
// any work.
std::vector<fs::path> CollectInputs(const BatchOptions& o) {
  std::vector<std::string> args = o.inputs;
  if (!o.fromList.empty()) {
    std::ifstream list(o.fromList);
    if (!list) throw Error(o.fromList + ": cannot read the list (--from-list): " + std::strerror(errno));
    for (std::string line; std::getline(list, line);) {
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      args.push_back(line);
    }
  }
  if (args.empty()) throw UsageError("no inputs: give model files or folders, or --from-list FILE");
  const ModelExtensions models;
  std::vector<fs::path> files;
  for (const std::string& arg : args) {
    std::error_code ec;
    const fs::path path = fs::absolute(arg, ec).lexically_normal();
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) throw Error(arg + ": no such file or folder");
    if (!fs::is_directory(status)) {
      files.push_back(path);
      continue;
    }
    const auto options = fs::directory_options::skip_permission_denied;
    auto add = [&](const fs::directory_entry& entry) {
      std::error_code e;
      if (entry.is_regular_file(e) && models.Matches(entry.path())) files.push_back(entry.path().lexically_normal());
    };
    if (o.recursive) {
      for (fs::recursive_directory_iterator it(path, options, ec), end; !ec && it != end; it.increment(ec)) add(*it);
    } else {
      for (fs::directory_iterator it(path, options, ec), end; !ec && it != end; it.increment(ec)) add(*it);
    }
    if (ec) throw Error(arg + ": cannot list the folder: " + ec.message());
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

// The deepest folder that holds every file: output names keep the path below it, so two
// files never get one name.
fs::path CommonFolder(const std::vector<fs::path>& files) {
  fs::path common = files.front().parent_path();
  for (const fs::path& f : files) {
    const fs::path dir = f.parent_path();
    fs::path shared;
    auto a = common.begin(), b = dir.begin();
    for (; a != common.end() && b != dir.end() && *a == *b; ++a, ++b) shared /= *a;
    common = shared;
  }
  return common;
}

bool UpToDate(const BatchFile& f) {
  std::error_code ec;
  const auto out = fs::last_write_time(f.output, ec);
  if (ec) return false;
  const auto in = fs::last_write_time(f.input, ec);
  return !ec && out >= in;
}

// --- the worker ---------------------------------------------------------------------------

// Renders the files whose indices arrive on `commands`, one JSON line each on `answers`,
// until the pipe closes. Runs in a forked child and never returns.
[[noreturn]] void WorkerMain(const BatchOptions& o, const std::vector<BatchFile>& files, int commands, int answers) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the batch
  // What a third-party importer prints itself (openddl-parser's "nullptr returned by
  // creating DDLNode.") would land in the progress bar; the library's own warnings come
  // through LoadOptions::warning into the report.
  if (const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC); null >= 0) {
    ::dup2(null, STDERR_FILENO);
    ::close(null);
  }
  uint32_t index = 0;
  for (;;) {
    ssize_t got = 0;
    while (got < ssize_t(sizeof index)) {
      const ssize_t n = ::read(commands, reinterpret_cast<char*>(&index) + got, sizeof index - size_t(got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(0);
      got += n;
    }
    const BatchFile& f = files.at(index);
    nlohmann::json answer{{"index", index}};
    std::vector<std::string> warnings;
    try {
      RenderJob job;
      job.scene = o.scene;
      job.scene.input = f.input.string();
      job.scene.warning = [&warnings](const std::string& w) { warnings.push_back(w); };
      job.output = f.output.string();
      job.format = ImageFormat::kPng;
      job.threads = o.threads;
      std::error_code ec;
      fs::create_directories(f.output.parent_path(), ec);
      if (ec) throw Error(f.output.parent_path().string() + ": cannot create the folder: " + ec.message());
      const RenderResult r = RenderToFile(job);
      const std::string nothing = NothingVisibleWarning(r, job.output);
      if (!nothing.empty()) warnings.push_back(nothing);
      answer["status"] = "ok";
    } catch (const std::exception& e) {
      answer["status"] = "failed";
      answer["error"] = detail::EscapeControlCharacters(e.what());
    }
    answer["warnings"] = warnings;
    const std::string line = answer.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    size_t sent = 0;
    while (sent < line.size()) {
      const ssize_t n = ::write(answers, line.data() + sent, line.size() - sent);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(1);
      sent += size_t(n);
    }
  }
}

struct Worker {
  pid_t pid = -1;
  int commands = -1, answers = -1;
  std::string pending;  // answer bytes read so far
  long file = -1;       // the file it renders, or -1: idle
  Clock::time_point started;
};

// --- the progress line --------------------------------------------------------------------

std::string Duration(double seconds) {
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

class Progress {
 public:
  Progress(size_t total, bool terminal) : total_(total), terminal_(terminal), start_(Clock::now()) {}

  // One file finished: on a terminal the bar is redrawn (a failure's line printed above
  // it); elsewhere one plain line per file.
  void Finished(const std::string& name, Status status, const std::string& error, double ms) {
    ++done_;
    failed_ += status == Status::kFailed;
    if (terminal_) {
      if (status == Status::kFailed) std::fprintf(stderr, "\r\033[Kfastshade: error: %s\n", error.c_str());
      Draw();
    } else {
      std::fprintf(stderr, "[%zu/%zu] %s: %s", done_, total_, name.c_str(), ToString(status));
      if (status == Status::kFailed) std::fprintf(stderr, ": %s", error.c_str());
      if (status == Status::kOk) std::fprintf(stderr, " (%.0f ms)", ms);
      std::fprintf(stderr, "\n");
    }
  }
  // The clock moved: redraw the rate and the ETA, at most ten times a second.
  void Tick() {
    if (terminal_ && Clock::now() - drawn_ > std::chrono::milliseconds(100)) Draw();
  }
  void End() {
    if (terminal_) std::fprintf(stderr, "\r\033[K");
  }
  double Seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  void Draw() {
    drawn_ = Clock::now();
    const double seconds = Seconds();
    const double rate = seconds > 0 ? double(done_) / seconds : 0;
    constexpr int kWidth = 30;
    const int filled = total_ ? int(double(kWidth) * double(done_) / double(total_)) : kWidth;
    std::string bar(size_t(filled), '#');
    bar.resize(kWidth, '.');
    std::string eta = done_ == total_ ? "0:00" : "--:--";
    if (rate > 0 && done_ < total_) eta = Duration(double(total_ - done_) / rate);
    std::fprintf(stderr, "\r\033[K[%s] %zu/%zu files, %zu failed, %.1f files/s, ETA %s", bar.c_str(), done_, total_,
                 failed_, rate, eta.c_str());
    std::fflush(stderr);
  }

  size_t total_, done_ = 0, failed_ = 0;
  bool terminal_;
  Clock::time_point start_, drawn_;
};

int Cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return int(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

}  // namespace

int RunBatch(const BatchOptions& o) {
  // Everything a usage error can come from is checked before a file is rendered.
  const std::vector<fs::path> inputs = CollectInputs(o);
  if (inputs.empty()) throw Error("no model files in the inputs (`fastshade formats` lists the extensions)");
  const fs::path root = CommonFolder(inputs);
  std::error_code ec;
  const fs::path outDir = fs::absolute(o.outDir, ec).lexically_normal();
  fs::create_directories(outDir, ec);
  if (!fs::is_directory(outDir, ec)) throw Error(o.outDir + ": cannot create the output folder");
  std::vector<BatchFile> files;
  for (size_t i = 0; i < inputs.size(); ++i) {
    if (i % size_t(o.shardCount) != size_t(o.shardIndex)) continue;  // --shard I/N
    fs::path rel = inputs[i].lexically_relative(root);
    files.push_back({inputs[i], outDir / rel.concat(".png")});
  }
  std::FILE* report = nullptr;
  if (!o.report.empty()) {
    report = std::fopen(o.report.c_str(), "w");
    if (!report) throw Error(o.report + ": cannot write the report (--report): " + std::strerror(errno));
  }

  Progress progress(files.size(), ::isatty(STDERR_FILENO) == 1);
  size_t failed = 0, skipped = 0, rendered = 0;
  auto record = [&](const BatchFile& f, Status status, const std::string& error, double ms,
                    const std::vector<std::string>& warnings) {
    failed += status == Status::kFailed;
    skipped += status == Status::kSkipped;
    rendered += status == Status::kOk;
    const std::string name = f.input.lexically_relative(root).string();
    progress.Finished(name, status, error, ms);
    if (report) {
      nlohmann::json line{{"file", f.input.string()},
                          {"output", f.output.string()},
                          {"status", ToString(status)},
                          {"error", error.empty() ? nlohmann::json(nullptr) : nlohmann::json(error)},
                          {"ms", std::round(ms * 100) / 100},
                          {"warnings", warnings}};
      std::fprintf(report, "%s\n", line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
      std::fflush(report);
    }
  };

  std::vector<size_t> queue;
  for (size_t i = 0; i < files.size(); ++i) {
    if (o.skipExisting && UpToDate(files[i]))
      record(files[i], Status::kSkipped, "", 0, {});
    else
      queue.push_back(i);
  }
  std::reverse(queue.begin(), queue.end());  // popped from the back: in order

  // A child that exits while we write to it must not kill us with SIGPIPE.
  ::signal(SIGPIPE, SIG_IGN);
  const int jobs = std::max(1, std::min<int>(o.jobs > 0 ? o.jobs : Cpus(), int(std::max<size_t>(queue.size(), 1))));
  std::vector<Worker> workers(size_t(queue.empty() ? 0 : jobs));
  auto spawn = [&](Worker& w) {
    int toChild[2], fromChild[2];
    if (::pipe2(toChild, O_CLOEXEC) != 0 || ::pipe2(fromChild, O_CLOEXEC) != 0)
      throw Error(std::string("cannot start a worker: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw Error(std::string("cannot start a worker: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(toChild[1]);
      ::close(fromChild[0]);
      for (const Worker& other : workers) {  // the other workers' pipes are theirs alone
        if (other.commands >= 0) ::close(other.commands);
        if (other.answers >= 0) ::close(other.answers);
      }
      if (report) ::close(::fileno(report));
      WorkerMain(o, files, toChild[0], fromChild[1]);
    }
    ::close(toChild[0]);
    ::close(fromChild[1]);
    w = Worker{};
    w.pid = pid;
    w.commands = toChild[1];
    w.answers = fromChild[0];
  };
  auto stop = [&](Worker& w, bool kill) {
    if (w.pid < 0) return 0;
    if (kill) ::kill(w.pid, SIGKILL);
    ::close(w.commands);
    ::close(w.answers);
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    w.pid = -1;
    w.commands = w.answers = -1;
    return status;
  };
  // A killed worker may leave its temporary file (WriteImage's "<output>.tmp-<pid>-...").
  auto removeTemporary = [](const BatchFile& f, pid_t pid) {
    const std::string prefix = f.output.filename().string() + ".tmp-" + std::to_string(pid) + "-";
    std::error_code e;
    for (const auto& entry : fs::directory_iterator(f.output.parent_path(), e))
      if (entry.path().filename().string().rfind(prefix, 0) == 0) fs::remove(entry.path(), e);
  };
  auto give = [&](Worker& w) {
    if (queue.empty()) return;
    const uint32_t index = uint32_t(queue.back());
    queue.pop_back();
    w.file = long(index);
    w.started = Clock::now();
    if (::write(w.commands, &index, sizeof index) != ssize_t(sizeof index)) {
      // Dead before its next file: the answer pipe's end tells, below.
    }
  };
  for (Worker& w : workers) {
    spawn(w);
    give(w);
  }

  auto busy = [&] { return std::any_of(workers.begin(), workers.end(), [](const Worker& w) { return w.file >= 0; }); };
  while (busy()) {
    // Wake for an answer, for the nearest deadline, and for the bar's clock.
    int waitMs = 250;
    const auto now = Clock::now();
    if (o.timeoutSeconds > 0)
      for (const Worker& w : workers)
        if (w.file >= 0) {
          const double left = o.timeoutSeconds - std::chrono::duration<double>(now - w.started).count();
          waitMs = std::min(waitMs, std::max(0, int(std::ceil(left * 1000))));
        }
    std::vector<pollfd> fds;
    for (const Worker& w : workers) fds.push_back({w.file >= 0 ? w.answers : -1, POLLIN, 0});
    const int ready = ::poll(fds.data(), nfds_t(fds.size()), waitMs);
    if (ready < 0 && errno != EINTR) throw Error(std::string("poll: ") + std::strerror(errno));
    for (size_t k = 0; k < workers.size(); ++k) {
      Worker& w = workers[k];
      if (w.file < 0) continue;
      const BatchFile& f = files[size_t(w.file)];
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - w.started).count();
      if (fds[k].revents != 0) {
        char buf[4096];
        const ssize_t n = ::read(w.answers, buf, sizeof buf);
        if (n > 0) w.pending.append(buf, size_t(n));
        const size_t newline = w.pending.find('\n');
        if (newline != std::string::npos) {
          const nlohmann::json answer = nlohmann::json::parse(w.pending.substr(0, newline), nullptr, false);
          w.pending.erase(0, newline + 1);
          const bool ok = !answer.is_discarded() && answer.value("status", "") == "ok";
          std::vector<std::string> warnings;
          if (!answer.is_discarded() && answer.contains("warnings"))
            warnings = answer["warnings"].get<std::vector<std::string>>();
          record(f, ok ? Status::kOk : Status::kFailed,
                 ok                      ? ""
                 : answer.is_discarded() ? f.input.string() + ": the worker's answer is garbled"
                                         : answer.value("error", "failed"),
                 ms, warnings);
          w.file = -1;
          give(w);
          continue;
        }
        if (n <= 0) {  // the worker died on this file
          const pid_t pid = w.pid;
          const int status = stop(w, false);
          std::string why = "the renderer died";
          if (WIFSIGNALED(status))
            why +=
                std::string(" (signal ") + std::to_string(WTERMSIG(status)) + ": " + strsignal(WTERMSIG(status)) + ")";
          else if (WIFEXITED(status))
            why += " (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
          removeTemporary(f, pid);
          record(f, Status::kFailed, f.input.string() + ": " + why, ms, {});
          w.file = -1;
          if (!queue.empty()) {
            spawn(w);
            give(w);
          }
          continue;
        }
      }
      if (o.timeoutSeconds > 0 && ms >= o.timeoutSeconds * 1000) {
        const pid_t pid = w.pid;
        stop(w, true);
        removeTemporary(f, pid);
        char limit[64];
        std::snprintf(limit, sizeof limit, "%g", o.timeoutSeconds);
        record(f, Status::kFailed, f.input.string() + ": not done within --timeout " + limit + " s", ms, {});
        w.file = -1;
        if (!queue.empty()) {
          spawn(w);
          give(w);
        }
      }
    }
    progress.Tick();
  }
  for (Worker& w : workers) stop(w, false);
  progress.End();
  if (report && std::fclose(report) != 0) throw Error(o.report + ": cannot write the report: " + std::strerror(errno));
  const double seconds = progress.Seconds();
  std::fprintf(stderr, "%zu files: %zu rendered, %zu skipped, %zu failed in %.1f s (%.1f files/s)\n", files.size(),
               rendered, skipped, failed, seconds, seconds > 0 ? double(rendered) / seconds : 0.0);
  return failed == 0 ? 0 : 1;
}

}  // namespace fastshade::cli
