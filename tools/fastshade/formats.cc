// fastshade formats: every model file extension LoadModel takes and which reader takes it
// (ModelFormats), so that what `fastshade render` accepts is what the installed assimp
// imports, listed rather than written down in the help.
#include <cstdio>

#include "cli.h"

namespace fastshade::cli {

int RunFormats() {
  const std::vector<ModelFormat> formats = ModelFormats();
  size_t own = 0;
  for (const ModelFormat& f : formats) own += f.reader == ModelFormat::Reader::kOwn;
  // A comment line first, so that a script reads the extensions as the lines that start
  // with a dot.
  std::printf("# %zu extensions: %zu by fastshade's own readers (assimp for a file they hand on), "
              "%zu by assimp %s\n",
              formats.size(), own, formats.size() - own, AssimpVersion().c_str());
  for (const ModelFormat& f : formats) {
    std::printf("%-10s %s\n", f.extension.c_str(),
                f.reader == ModelFormat::Reader::kOwn ? "fastshade" : "assimp");
  }
  return 0;
}

}  // namespace fastshade::cli
