// The figures of docs/HIGHLIGHTS.md: highlight-aware Gouraud against classic Gouraud and
// exact Phong (images, heat maps, errors in the highlight region), and the speed of
// adaptive shading on the standard scenes.
//
//   fastshade_highlight_report --images docs/img       composites and the error table
//   fastshade_highlight_report --scenes bench          bench/models/icosphere{80,320}.obj and
//                                                      bench/scenes/highlight_ico{80,320}.json
//   fastshade_highlight_report --speed [--frames N] [--threads T] [--size WxH] [--only MODEL]
//
// Timings: frames alternate between the two settings compared (off, on, on, off, ...), so
// a machine shared with other work slows both alike; the median of each is reported.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "fastshade/fastshade.h"
#include "highlight_scenes.h"

namespace {

using namespace fastshade;

// ---- images ----

// The heat map colour of an error of d levels: black at 0 through blue, magenta, orange to
// pale yellow at kHeatMax and above.
constexpr int kHeatMax = 64;
void HeatColor(int d, uint8_t* rgb) {
  static const float stops[5][3] = {{0, 0, 0}, {0.1f, 0.1f, 0.8f}, {0.85f, 0.1f, 0.7f}, {1, 0.55f, 0.1f}, {1, 1, 0.75f}};
  const float t = std::min(1.0f, float(d) / kHeatMax) * 4.0f;
  const int i = std::min(3, int(t));
  const float f = t - float(i);
  for (int k = 0; k < 3; ++k) rgb[k] = uint8_t(std::lround(255 * (stops[i][k] + f * (stops[i + 1][k] - stops[i][k]))));
}

Image Heat(const Image& a, const Image& b) {
  Image out(a.width, a.height);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(a.Pixel(x, y)[k]) - int(b.Pixel(x, y)[k])));
      HeatColor(d, out.Pixel(x, y));
    }
  return out;
}

void Blit(const Image& src, int x0, int y0, Image* dst) {
  for (int y = 0; y < src.height; ++y) std::memcpy(dst->Pixel(x0, y0 + y), src.Pixel(0, y), size_t(src.width) * 3);
}

using fastshade::scenes::ErrorIn;
using fastshade::scenes::HighlightRegion;
using Errors = fastshade::scenes::RegionError;

// Median frame time (ms) of each scene, frames alternating between them; `ratio` (if
// given): for each scene the median over the rounds of (scene 0's time / its time) in the
// same round, which a load that changes between rounds disturbs less than the ratio of
// the medians.
std::vector<double> TimeInterleaved(const std::vector<Scene>& scenes, int frames, int threads,
                                    std::vector<RenderStats>* stats, std::vector<double>* ratio = nullptr) {
  RenderOptions options;
  options.threads = threads;
  std::vector<std::vector<double>> ms(scenes.size());
  stats->assign(scenes.size(), RenderStats{});
  Image image;
  for (size_t i = 0; i < scenes.size(); ++i) RenderInto(scenes[i], &image, options, &(*stats)[i]);  // warm-up
  for (int f = 0; f < frames; ++f)
    for (size_t j = 0; j < scenes.size(); ++j) {
      const size_t i = f % 2 ? scenes.size() - 1 - j : j;  // ABBA order
      const auto t0 = std::chrono::steady_clock::now();
      RenderInto(scenes[i], &image, options, &(*stats)[i]);
      ms[i].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
  if (ratio) {
    ratio->clear();
    for (size_t i = 0; i < scenes.size(); ++i) {
      std::vector<double> r;
      for (int f = 0; f < frames; ++f) r.push_back(ms[0][f] / ms[i][f]);
      std::sort(r.begin(), r.end());
      ratio->push_back(r[r.size() / 2]);
    }
  }
  std::vector<double> median;
  for (auto& m : ms) {
    std::sort(m.begin(), m.end());
    median.push_back(m[m.size() / 2]);
  }
  return median;
}

int Images(const std::string& dir, int threads, int frames) {
  struct Case {
    std::string name, file;
    Scene scene;
  };
  std::vector<Case> cases = {{"icosphere, 80 faces", "highlights_ico80", scenes::IcosphereScene(1)},
                             {"icosphere, 320 faces", "highlights_ico320", scenes::IcosphereScene(2)},
                             {"bunny, 3674 faces", "highlights_bunny", scenes::BunnyScene()}};
  std::printf("| scene | region px | peak Phong | peak classic | peak highlight | RMS classic | RMS highlight | "
              "factor | max classic | max highlight | split / pieces | ms reference | ms highlight |\n"
              "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
  for (Case& c : cases) {
    Scene s = c.scene;
    const std::vector<bool> region = HighlightRegion(s);
    s.shading.model = ShadingModel::kPhong, s.shading.method = "exact";
    const Image phong = Render(s);
    s.shading.model = ShadingModel::kGouraud, s.shading.method = "reference";
    const Image classic = Render(s);
    Scene h = s;
    h.shading.method = "highlight";
    const Image hl = Render(h);
    std::vector<RenderStats> st;
    const std::vector<double> ms = TimeInterleaved({s, h}, frames, threads, &st);
    const Errors p = ErrorIn(phong, phong, region), ec = ErrorIn(classic, phong, region), eh = ErrorIn(hl, phong, region);
    std::printf("| %s | %d | %d | %d | %d | %.2f | %.2f | %.1f× | %d | %d | %llu / %llu | %.2f | %.2f |\n", c.name.c_str(),
                p.pixels, p.peak, ec.peak, eh.peak, ec.rms, eh.rms, ec.rms / eh.rms, ec.maxError, eh.maxError,
                (unsigned long long)st[1].triangles_split, (unsigned long long)st[1].highlight_pieces, ms[0], ms[1]);
    // Top: classic Gouraud, highlight, exact Phong. Bottom: |classic − Phong| and
    // |highlight − Phong| as heat maps, and the highlight region; then the heat scale.
    const int w = s.width, ht = s.height, legend = 24;
    Image out(3 * w, 2 * ht + legend);
    Blit(classic, 0, 0, &out), Blit(hl, w, 0, &out), Blit(phong, 2 * w, 0, &out);
    Blit(Heat(classic, phong), 0, ht, &out), Blit(Heat(hl, phong), w, ht, &out);
    Image mask(w, ht);
    for (size_t i = 0; i < region.size(); ++i)
      for (int k = 0; k < 3; ++k) mask.rgb[i * 3 + k] = region[i] ? phong.rgb[i * 3 + k] : uint8_t(phong.rgb[i * 3 + k] / 4);
    Blit(mask, 2 * w, ht, &out);
    for (int x = 0; x < 3 * w; ++x) {  // the scale: 0 to kHeatMax levels over the width, ticks every 8
      const int d = x * kHeatMax / (3 * w - 1);
      for (int y = 0; y < legend; ++y) HeatColor(d, out.Pixel(x, 2 * ht + y));
      if ((x * kHeatMax) % (3 * w - 1) < kHeatMax && d % 8 == 0)
        for (int y = 0; y < legend / 3; ++y) std::memset(out.Pixel(x, 2 * ht + y), 255, 3);
    }
    WriteImage(out, dir + "/" + c.file + ".png");
  }
  return 0;
}

// ---- the icosphere scenes as files, for `fastshade render` ----

void WriteScene(const Scene& s, const std::string& objName, const std::string& root) {
  const Mesh& m = s.models[0].mesh;
  {
    std::ofstream obj(root + "/models/" + objName + ".obj");
    obj << "# written by bench/highlight_report.cc (--scenes): icosphere, " << m.TriangleCount() << " faces\n";
    char line[160];
    for (Vec3 p : m.positions) std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", p.x, p.y, p.z), obj << line;
    for (Vec3 n : m.normals) std::snprintf(line, sizeof line, "vn %.9g %.9g %.9g\n", n.x, n.y, n.z), obj << line;
    for (size_t t = 0; t < m.indices.size(); t += 3) {
      std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", m.indices[t] + 1, m.indices[t] + 1, m.indices[t + 1] + 1,
                    m.indices[t + 1] + 1, m.indices[t + 2] + 1, m.indices[t + 2] + 1);
      obj << line;
    }
  }
  auto v3 = [](Vec3 v) {
    char b[100];
    std::snprintf(b, sizeof b, "[%.9g, %.9g, %.9g]", v.x, v.y, v.z);
    return std::string(b);
  };
  const Camera& c = *s.camera;
  const Material& mat = s.models[0].material;
  std::ofstream json(root + "/scenes/highlight_ico" + objName.substr(std::strlen("icosphere")) + ".json");
  json << "{\n  \"image\": {\"width\": " << s.width << ", \"height\": " << s.height << ", \"background\": " << v3(s.background)
       << "},\n  \"camera\": {\"eye\": " << v3(c.eye) << ", \"target\": " << v3(c.target) << ", \"up\": " << v3(c.up)
       << ", \"fov_y\": " << c.fov_y << ", \"near\": " << c.near << ", \"far\": " << c.far << "},\n  \"ambient\": "
       << v3(s.ambient) << ",\n  \"lights\": [";
  for (size_t i = 0; i < s.lights.size(); ++i)
    json << (i ? ",\n             " : "") << "{\"direction\": " << v3(s.lights[i].direction) << ", \"color\": "
         << v3(s.lights[i].color) << "}";
  json << "],\n  \"models\": [{\"file\": \"../models/" << objName << ".obj\", \"material\": {\"ambient\": " << v3(mat.ambient)
       << ", \"diffuse\": " << v3(mat.diffuse) << ", \"specular\": " << v3(mat.specular)
       << ", \"shininess\": " << mat.shininess << "}}],\n  \"shading\": {\"model\": \"gouraud\", \"method\": \"highlight\"}\n}\n";
}

// ---- adaptive shading ----

int Speed(int frames, int threads, int width, int height, const std::string& only) {
  std::printf("Adaptive shading: %dx%d, %d thread(s), SIMD %s, median of %d interleaved frames each\n\n"
              "| scene | model/method | n | ms full | ms adaptive | speedup (paired) | full model |\n"
              "|---|---|--:|--:|--:|--:|--:|\n",
              width, height, threads, ActiveSimdTarget().c_str(), frames);
  const std::pair<ShadingModel, const char*> models[] = {{ShadingModel::kPhong, "exact"},
                                                         {ShadingModel::kGouraud, "reference"},
                                                         {ShadingModel::kGouraud, "highlight"},
                                                         {ShadingModel::kFlat, "face"}};
  for (const auto& [name, base] : scenes::AdaptiveStandardScenes(width, height, false))
    for (const auto& [model, method] : models)
      for (float n : {8.0f, 64.0f, 512.0f}) {
        if (!only.empty() && only != ToString(model)) continue;
        Scene s = base;
        s.shading.model = model;
        s.shading.method = method;
        for (Model& m : s.models) m.material.shininess = n;
        Scene a = s;
        a.shading.adaptive = true;
        std::vector<RenderStats> st;
        std::vector<double> ratio;
        const std::vector<double> ms = TimeInterleaved({s, a}, frames, threads, &st, &ratio);
        std::printf("| %s | %s/%s | %g | %.2f | %.2f | %.2f× | %.1f%% |\n", name.c_str(), ToString(model), method, n, ms[0],
                    ms[1], ratio[1],
                    100.0 * double(st[1].triangles_full_model) / double(std::max<uint64_t>(1, st[1].triangles_setup)));
        std::fflush(stdout);
      }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string images, scenes, only;  // only: one shading model for --speed
  bool speed = false;
  int frames = 15, threads = 1, width = 1280, height = 720;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--images") images = next();
    else if (a == "--scenes") scenes = next();
    else if (a == "--speed") speed = true;
    else if (a == "--only") only = next();
    else if (a == "--frames") frames = std::max(1, std::atoi(next().c_str()));
    else if (a == "--threads") threads = std::max(0, std::atoi(next().c_str()));
    else if (a == "--size") {
      if (std::sscanf(next().c_str(), "%dx%d", &width, &height) != 2) return 2;
    } else {
      std::fprintf(stderr, "usage: %s [--images DIR] [--scenes BENCH_DIR] [--speed] [--frames N] [--threads T] [--size WxH] [--only MODEL]\n",
                   argv[0]);
      return 2;
    }
  }
  try {
    if (!scenes.empty()) {
      WriteScene(scenes::IcosphereScene(1), "icosphere80", scenes);
      WriteScene(scenes::IcosphereScene(2), "icosphere320", scenes);
    }
    if (!images.empty()) Images(images, threads, frames);
    if (speed) Speed(frames, threads, width, height, only);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
