// Micro-benchmarks: triangle setup, whole frames by shading model, SIMD against the
// scalar reference. Run: build/release/bench/fastshade_microbench
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "fastshade/fastshade.h"
#include "geometry/weld.h"
#include "io/model_reader.h"
#include "util/parallel.h"
#include "raster/setup.h"
#include "test_scenes.h"

namespace {

using namespace fastshade;

void BM_SetupTriangle(benchmark::State& state) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1000.0f);
  std::vector<raster::ScreenVertex> v(3 * 1024);
  for (auto& p : v) p = {u(rng), u(rng), 0.5f, 1.0f, {0.1f, 0.2f, 0.3f}};
  raster::SetupOptions options;
  options.numPlanes = 3;
  raster::TriangleSetup out;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(raster::SetupTriangle(&v[(i++ % 1024) * 3], 1920, 1080, options, &out));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SetupTriangle);

// A 1920x1080 frame of the sphere-on-plane scene; arg 0: model, arg 1: scalar reference.
void BM_Frame(benchmark::State& state) {
  Scene scene = scenes::SphereOnPlane(1920, 1080, ShadingModel(state.range(0)));
  scene.models[0].mesh = scenes::UvSphere(128, 256, 0.8f);
  RenderOptions options;
  options.scalar_reference = state.range(1) != 0;
  RenderStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(Render(scene, options, &stats));
  state.counters["Mpix/s"] = benchmark::Counter(double(stats.pixels_shaded) * state.iterations() / 1e6,
                                                benchmark::Counter::kIsRate);
  state.SetLabel(std::string(ToString(scene.shading.model)) + (options.scalar_reference ? " scalar" : " simd"));
}
BENCHMARK(BM_Frame)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

// A 1M-triangle UV sphere as binary STL (bench/make_stl.py's layout: corners shared bit
// for bit between facets), written once per process; normals zero or the facets' own.
std::string SphereStl(bool facetNormals) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            (facetNormals ? "fastshade_bench_facet.stl" : "fastshade_bench_zero.stl")).string();
  static bool written[2] = {false, false};
  if (written[facetNormals]) return path;
  constexpr int kRings = 501, kSegments = 1000;
  std::vector<Vec3> points;
  for (int i = 0; i <= kRings; ++i) {
    for (int j = 0; j <= kSegments; ++j) {
      const double theta = M_PI * i / kRings, phi = 2 * M_PI * (j % kSegments) / kSegments;
      points.push_back(Vec3(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                            float(-std::sin(theta) * std::sin(phi))));
    }
  }
  auto at = [&](int i, int j) { return points[size_t(i) * (kSegments + 1) + size_t(j)]; };
  std::vector<std::array<Vec3, 3>> faces;
  for (int i = 0; i < kRings; ++i) {
    for (int j = 0; j < kSegments; ++j) {
      const Vec3 a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (i != 0) faces.push_back({a, b, d});
      if (i != kRings - 1) faces.push_back({b, c, d});
    }
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  char header[80] = {};
  std::fwrite(header, 1, 80, f);
  const auto count = static_cast<uint32_t>(faces.size());
  std::fwrite(&count, 4, 1, f);
  for (const auto& face : faces) {
    Vec3 n(0, 0, 0);
    if (facetNormals) n = Normalize(Cross(face[1] - face[0], face[2] - face[0]));
    const float record[12] = {n.x, n.y, n.z, face[0].x, face[0].y, face[0].z,
                              face[1].x, face[1].y, face[1].z, face[2].x, face[2].y, face[2].z};
    const uint16_t attribute = 0;
    std::fwrite(record, 4, 12, f);
    std::fwrite(&attribute, 2, 1, f);
  }
  std::fclose(f);
  written[facetNormals] = true;
  return path;
}

// Loading that STL with warm memory (the allocator reuses the last iteration's blocks),
// so what it measures is the reader's work, not page faults; arg 0: facet normals, arg
// 1: threads. The whole process's figure is bench/end_to_end.py's.
void BM_LoadBinaryStl(benchmark::State& state) {
  const std::string path = SphereStl(state.range(0) != 0);
  const int threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    Mesh mesh;
    parallel::WithThreads(threads, [&] { mesh = LoadModel(path); });
    benchmark::DoNotOptimize(mesh.positions.data());
  }
  state.SetLabel(std::string(state.range(0) ? "facet normals" : "zero normals") + ", " +
                 std::to_string(threads) + " threads");
}
BENCHMARK(BM_LoadBinaryStl)->ArgsProduct({{0, 1}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();

// The 1M-triangle torus GLBs of bench/make_gltf.py (run from the repository root after
// `python3 bench/make_gltf.py`), with warm memory as above: arg 0: normals in the file
// (else computed), arg 1: the direct reader (LoadModel) or the assimp path
// (detail::LoadModelWithAssimp), on 2 threads. docs/PERFORMANCE.md, "Loading a model".
void BM_LoadGltf(benchmark::State& state) {
  const std::string path = state.range(0) ? "bench/models/torus1m.glb" : "bench/models/torus1m_nonormals.glb";
  const bool viaAssimp = state.range(1) != 0;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("no " + path + ": run python3 bench/make_gltf.py from the repository root").c_str());
    return;
  }
  for (auto _ : state) {
    Mesh mesh;
    parallel::WithThreads(2, [&] { mesh = viaAssimp ? detail::LoadModelWithAssimp(path) : LoadModel(path); });
    benchmark::DoNotOptimize(mesh.positions.data());
  }
  state.SetLabel(std::string(state.range(0) ? "file normals" : "computed normals") + ", " +
                 (viaAssimp ? "assimp" : "direct"));
}
BENCHMARK(BM_LoadGltf)->ArgsProduct({{1, 0}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

// The zero-normal STL's two steps on their own, on warm memory: the position weld
// (detail::WeldCorners over the file's corners, as the reader keys them) and the smooth
// normals of the welded mesh; arg: threads.
struct WeldInput {
  std::vector<unsigned char> file;
  size_t corners = 0;
  detail::WeldKey<3> Key(size_t c) const {
    float p[3];
    std::memcpy(p, file.data() + 84 + 50 * (c / 3) + 12 + 12 * (c % 3), sizeof p);
    return {detail::FoldedBits(p[0]), detail::FoldedBits(p[1]), detail::FoldedBits(p[2])};
  }
};
const WeldInput& ZeroNormalStl() {
  static const WeldInput input = [] {
    WeldInput in;
    const std::string path = SphereStl(false);
    in.file.resize(std::filesystem::file_size(path));
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (std::fread(in.file.data(), 1, in.file.size(), f) != in.file.size()) std::abort();
    std::fclose(f);
    in.corners = (in.file.size() - 84) / 50 * 3;
    return in;
  }();
  return input;
}

void BM_WeldCorners(benchmark::State& state) {
  const WeldInput& in = ZeroNormalStl();
  std::vector<uint32_t> index(in.corners);
  for (auto _ : state) {
    parallel::WithThreads(int(state.range(0)), [&] {
      benchmark::DoNotOptimize(
          detail::WeldCorners<3>(in.corners, [&](size_t c) { return in.Key(c); }, index.data()).size());
    });
  }
}
BENCHMARK(BM_WeldCorners)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SmoothNormals(benchmark::State& state) {
  const Mesh loaded = LoadModel(SphereStl(false));
  Mesh mesh = loaded;
  for (auto _ : state) {
    parallel::WithThreads(int(state.range(0)), [&] { detail::SmoothNormalsOfWelded(mesh, 180.0f); });
    benchmark::DoNotOptimize(mesh.normals.data());
  }
}
BENCHMARK(BM_SmoothNormals)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();


}  // namespace

BENCHMARK_MAIN();
