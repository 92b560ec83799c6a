// fastshade thumbnail: the freedesktop thumbnailer convention (Exec=fastshade thumbnail -s %s
// %i %o): a square PNG of the model, transparent around it, anti-aliased, from the iso view
// with the format's up axis, in the model's own colours; within a time budget, and no file
// at all where something fails, so that the desktop falls back to its generic icon.
#include <filesystem>

#include "cli.h"

namespace fastshade::cli {

int RunThumbnail(const ThumbnailOptions& t) {
  const std::string input = InputPathFromArgument(t.input);
  Watchdog watchdog(t.timeoutSeconds, input);
  RenderJob job;
  job.scene.input = input;
  job.scene.width = job.scene.height = t.size;
  job.scene.backgroundMode = BackgroundMode::kTransparent;
  job.scene.samples = kRenderSamples;
  job.scene.maxTriangles = t.maxTriangles;
  job.scene.creaseAngle = t.creaseAngle;
  if (Lower(std::filesystem::path(input).extension().string()) != ".json") {  // a scene file places its own camera
    job.scene.view = "iso";
    job.scene.up = t.up ? *t.up : DefaultUpAxis(input);
  } else if (t.up) {
    job.scene.up = t.up;
  }
  job.output = t.output;
  job.format = ImageFormat::kPng;  // whatever the name the desktop hands over
  job.threads = t.threads;
  job.emptyPicture = EmptyPicture::kRefuse;
  RenderToFile(job, &watchdog);
  return 0;
}

}  // namespace fastshade::cli
