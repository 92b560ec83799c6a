// Shared pieces of the libFuzzer targets (tests/fuzz/README in docs/ROBUSTNESS.md).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace fastshade::fuzz {

// A private scratch directory for this fuzzing process (several fuzzers may run at
// once, and libFuzzer's -jobs/-fork start several processes of one target).
inline const std::string& ScratchDir() {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/fastshade-fuzz-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) {
      std::perror("mkdtemp");
      std::abort();
    }
    return pattern;
  }();
  return dir;
}

// Writes bytes to path (replacing it); aborts on an I/O error, which is not a finding.
inline void WriteFile(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();
  }
}

// Budgets for fuzzing: far smaller than the defaults, so that a small input which
// legitimately describes a big model is refused instead of timing out the fuzzer.
inline constexpr size_t kFuzzMaxTriangles = 200'000;

}  // namespace fastshade::fuzz
