// fastshade_osmesa: an independent reference renderer for fastshade scenes on Mesa's llvmpipe
// (through OSMesa, no window system). It uses fastshade only to build the Scene and to get the
// camera matrices, so the comparison tests check fastshade's rasterization and shading against
// a different implementation of the same lighting model, and benchmarks can time llvmpipe.
//
//   fastshade_osmesa [--shading flat|gouraud|phong] [--size WxH] [--shininess N] [--frames N]
//                    [--threads N] [--verbose] (SCENE.json | MODEL | --builtin) -o out.png

// Prototypes only so that decltype(&::glFoo) names each entry point's type; every function is
// called through a pointer from OSMesaGetProcAddress (see LoadGl). Defined before osmesa.h,
// which includes gl.h and glext.h.
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fastshade/error.h"
#include "fastshade/image.h"
#include "fastshade/io.h"
#include "fastshade/math.h"
#include "fastshade/render.h"
#include "fastshade/scene.h"

namespace {

using fastshade::Error;
using fastshade::Vec3;

// --- GL entry points -------------------------------------------------------------------------
// libOSMesa exports the GL symbols itself, but libGL (glvnd) exports the same names and
// dispatches through GLX/EGL, which knows nothing of an OSMesa context; whichever library the
// dynamic linker sees first would win. Fetching every function from OSMesaGetProcAddress makes
// the program independent of link order and of libGL.
// clang-format off
#define FASTSHADE_GL_FUNCTIONS(X)                                                                \
  X(GetString) X(GetError) X(Viewport) X(ClearColor) X(ClearDepth) X(Clear)                      \
  X(Enable) X(Disable) X(CullFace) X(FrontFace) X(DepthFunc) X(DepthMask) X(PixelStorei)         \
  X(ReadPixels) X(ReadBuffer) X(Finish) X(GenBuffers) X(BindBuffer) X(BufferData)                \
  X(DeleteBuffers) X(GenVertexArrays) X(BindVertexArray) X(DeleteVertexArrays)                   \
  X(EnableVertexAttribArray) X(VertexAttribPointer) X(CreateShader) X(ShaderSource)              \
  X(CompileShader) X(GetShaderiv) X(GetShaderInfoLog) X(DeleteShader) X(CreateProgram)           \
  X(AttachShader) X(BindAttribLocation) X(BindFragDataLocation) X(LinkProgram)                   \
  X(GetProgramiv) X(GetProgramInfoLog) X(UseProgram) X(DeleteProgram) X(GetUniformLocation)      \
  X(Uniform1i) X(Uniform1f) X(Uniform3fv) X(UniformMatrix4fv) X(GenFramebuffers)                 \
  X(BindFramebuffer) X(FramebufferRenderbuffer) X(CheckFramebufferStatus)                        \
  X(DeleteFramebuffers) X(GenRenderbuffers) X(BindRenderbuffer) X(RenderbufferStorage)           \
  X(DeleteRenderbuffers) X(DrawElements) X(DrawArrays)
// clang-format on

namespace gl {
#define FASTSHADE_GL_DECLARE(name) decltype(&::gl##name) name = nullptr;
FASTSHADE_GL_FUNCTIONS(FASTSHADE_GL_DECLARE)
#undef FASTSHADE_GL_DECLARE
}  // namespace gl

void LoadGl() {
#define FASTSHADE_GL_LOAD(name)                                                      \
  gl::name = reinterpret_cast<decltype(gl::name)>(OSMesaGetProcAddress("gl" #name)); \
  if (gl::name == nullptr) throw Error("OSMesa has no GL entry point gl" #name);
  FASTSHADE_GL_FUNCTIONS(FASTSHADE_GL_LOAD)
#undef FASTSHADE_GL_LOAD
}

void CheckGl(const char* what) {
  const GLenum error = gl::GetError();
  if (error != GL_NO_ERROR) {
    char message[128];
    std::snprintf(message, sizeof message, "GL error 0x%04x after %s", unsigned(error), what);
    throw Error(message);
  }
}

// --- command line ----------------------------------------------------------------------------
struct Options {
  std::optional<fastshade::ShadingModel> shading;
  int width = 0, height = 0;  // 0: the scene's size
  std::optional<float> shininess;
  int frames = 1;
  int threads = 0;  // 0: llvmpipe's default (LP_NUM_THREADS if set, else one per core)
  bool verbose = false;
  bool builtin = false;
  std::string input;
  std::string output;
};

constexpr const char* kUsage =
    "usage: fastshade_osmesa [--shading flat|gouraud|phong] [--size WxH] [--shininess N] "
    "[--frames N] [--threads N] [--verbose] (SCENE.json | MODEL | --builtin) -o out.png";

int ParseInt(const std::string& flag, const std::string& text, int lo, int hi) {
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || value < lo || value > hi) {
    throw Error(flag + ": expected an integer in [" + std::to_string(lo) + ", " +
                std::to_string(hi) + "], got '" + text + "'");
  }
  return int(value);
}

Options ParseArgs(int argc, char** argv) {
  Options options;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw Error(std::string(argv[i]) + ": missing value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--shading") {
      const std::string name = value(i);
      options.shading = fastshade::ParseShadingModel(name);
      if (!options.shading) throw Error("--shading: unknown shading model '" + name + "'");
    } else if (arg == "--size") {
      const std::string size = value(i);
      const size_t x = size.find('x');
      if (x == std::string::npos) throw Error("--size: expected WxH, got '" + size + "'");
      options.width = ParseInt("--size", size.substr(0, x), 1, fastshade::kMaxImageSide);
      options.height = ParseInt("--size", size.substr(x + 1), 1, fastshade::kMaxImageSide);
    } else if (arg == "--shininess") {
      const std::string text = value(i);
      char* end = nullptr;
      const float s = std::strtof(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !(s >= 0.0f) || !std::isfinite(s)) {
        throw Error("--shininess: expected a number >= 0, got '" + text + "'");
      }
      options.shininess = s;
    } else if (arg == "--frames") {
      options.frames = ParseInt("--frames", value(i), 1, 100000);
    } else if (arg == "--threads") {
      options.threads = ParseInt("--threads", value(i), 0, 1024);
    } else if (arg == "--verbose") {
      options.verbose = true;
    } else if (arg == "--builtin") {
      options.builtin = true;
    } else if (arg == "-o" || arg == "--output") {
      options.output = value(i);
    } else if (arg == "-h" || arg == "--help") {
      std::printf("%s\n", kUsage);
      std::exit(0);
    } else if (!arg.empty() && arg[0] == '-') {
      throw Error("unknown option " + arg);
    } else {
      if (!options.input.empty()) throw Error("more than one input: " + options.input + ", " + arg);
      options.input = arg;
    }
  }
  if (options.builtin == !options.input.empty()) {
    throw Error("give exactly one of SCENE.json, MODEL or --builtin");
  }
  // A timing run may skip the image; a plain render without one would do nothing.
  if (options.output.empty() && options.frames <= 1) throw Error("missing -o out.png");
  return options;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  return std::equal(
      suffix.rbegin(), suffix.rend(), s.rbegin(),
      [](unsigned char a, unsigned char b) { return std::tolower(a) == std::tolower(b); });
}

fastshade::Scene BuildScene(const Options& options) {
  fastshade::Scene scene = options.builtin ? fastshade::BuiltinScene()
                           : EndsWith(options.input, ".json")
                               ? fastshade::LoadScene(options.input)
                               : fastshade::SceneFromModel(options.input);
  if (options.shading) {
    scene.shading.model = *options.shading;
    scene.shading.method.clear();  // the scene's method may belong to another model
  }
  if (options.width > 0) {
    scene.width = options.width;
    scene.height = options.height;
  }
  if (options.shininess) {
    for (fastshade::Model& model : scene.models) model.material.shininess = *options.shininess;
  }
  return scene;
}

// --- shaders ---------------------------------------------------------------------------------
constexpr int kMaxLights = 8;

// Shared by all shading models. L and H are per light and the same for every pixel (the
// viewer is at infinity), so the host computes them once, as fastshade does.
constexpr const char* kLighting = R"(
uniform vec3 uAmbient;  // scene ambient times material ambient
uniform vec3 uKd;
uniform vec3 uKs;
uniform float uShininess;
uniform int uLightCount;
uniform vec3 uLightL[8];
uniform vec3 uLightH[8];
uniform vec3 uLightColor[8];

vec3 Shade(vec3 n) {
  vec3 c = uAmbient;
  for (int i = 0; i < uLightCount; ++i) {
    float ndl = max(dot(n, uLightL[i]), 0.0);
    float ndh = max(dot(n, uLightH[i]), 0.0);
    // GLSL leaves pow(0, y) undefined; C's pow gives 0 for y > 0 and 1 for y == 0.
    float spec = ndh > 0.0 ? pow(ndh, uShininess) : (uShininess == 0.0 ? 1.0 : 0.0);
    c += uLightColor[i] * (uKd * ndl + uKs * spec);
  }
  return clamp(c, 0.0, 1.0);
}

// Normalize that gives zero for a zero vector instead of NaN (fastshade::Normalize).
vec3 SafeNormalize(vec3 v) {
  float len2 = dot(v, v);
  return len2 > 0.0 ? v * inversesqrt(len2) : vec3(0.0);
}
)";

constexpr const char* kVertexShader = R"(
uniform mat4 uViewFromWorld;
uniform mat4 uClipFromView;
in vec3 aPosition;  // world space
in vec3 aNormal;    // world space, unit

#if defined(PER_PIXEL)
INTERP out vec3 vNormal;
#else
INTERP out vec3 vFront;
INTERP out vec3 vBack;
#endif

void main() {
  gl_Position = uClipFromView * (uViewFromWorld * vec4(aPosition, 1.0));
#if defined(PER_PIXEL)
  vNormal = aNormal;
#else
  vFront = Shade(aNormal);
#if defined(TWO_SIDED)
  vBack = Shade(-aNormal);
#else
  vBack = vFront;
#endif
#endif
}
)";

constexpr const char* kFragmentShader = R"(
#if defined(PER_PIXEL)
INTERP in vec3 vNormal;
#else
INTERP in vec3 vFront;
INTERP in vec3 vBack;
#endif
out vec4 fragColor;

void main() {
#if defined(PER_PIXEL)
  vec3 n = SafeNormalize(vNormal);
#if defined(TWO_SIDED)
  if (!gl_FrontFacing) n = -n;
#endif
  fragColor = vec4(Shade(n), 1.0);
#else
  fragColor = vec4(gl_FrontFacing ? vFront : vBack, 1.0);
#endif
}
)";

GLuint CompileShader(GLenum type, const std::string& source) {
  const GLuint shader = gl::CreateShader(type);
  const char* text = source.c_str();
  gl::ShaderSource(shader, 1, &text, nullptr);
  gl::CompileShader(shader);
  GLint ok = GL_FALSE;
  gl::GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl::GetShaderInfoLog(shader, sizeof log, nullptr, log);
    for (char& c : log) c = (c == '\n') ? ' ' : c;  // one line on stderr
    throw Error(std::string("shader compile failed: ") + log);
  }
  return shader;
}

// Flat shading un-indexes the mesh with face normals, so its colours are the same at the three
// vertices: `flat` then takes exactly that colour instead of interpolating three equal values.
GLuint BuildProgram(const std::string& glslVersion, const fastshade::Scene& scene) {
  std::string header = "#version " + glslVersion + "\n";
  const fastshade::ShadingModel model = scene.shading.model;
  if (model == fastshade::ShadingModel::kPhong) header += "#define PER_PIXEL 1\n";
  if (scene.two_sided) header += "#define TWO_SIDED 1\n";
  if (model == fastshade::ShadingModel::kFlat) {
    header += "#define INTERP flat\n";
  } else if (scene.shading.perspective_correct) {
    header += "#define INTERP smooth\n";
  } else {
    header += "#define INTERP noperspective\n";
  }
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, header + kLighting + kVertexShader);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, header + kLighting + kFragmentShader);
  const GLuint program = gl::CreateProgram();
  gl::AttachShader(program, vs);
  gl::AttachShader(program, fs);
  // Bound by name rather than layout(location), which GLSL 1.30 (the fallback) lacks.
  gl::BindAttribLocation(program, 0, "aPosition");
  gl::BindAttribLocation(program, 1, "aNormal");
  gl::BindFragDataLocation(program, 0, "fragColor");
  gl::LinkProgram(program);
  GLint ok = GL_FALSE;
  gl::GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl::GetProgramInfoLog(program, sizeof log, nullptr, log);
    for (char& c : log) c = (c == '\n') ? ' ' : c;
    throw Error(std::string("shader link failed: ") + log);
  }
  gl::DeleteShader(vs);
  gl::DeleteShader(fs);
  CheckGl("building the shaders");
  return program;
}

// --- geometry --------------------------------------------------------------------------------
struct GpuModel {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;  // vertices (flat) or indices to draw
  bool indexed = false;
  const fastshade::Material* material = nullptr;
};

// World-space positions and normals, interleaved, 6 floats a vertex.
std::vector<float> WorldVertices(const fastshade::Scene& scene, const fastshade::Model& model, bool flat,
                                 std::vector<uint32_t>* indices) {
  const fastshade::Mat4 worldFromObject = fastshade::WorldFromModel(scene, model);
  const fastshade::Mat4 normalFromObject = worldFromObject.Inverse().Transpose();
  const fastshade::Mesh& mesh = model.mesh;
  std::vector<Vec3> world(mesh.positions.size());
  for (size_t i = 0; i < world.size(); ++i) {
    world[i] = worldFromObject.TransformPoint(mesh.positions[i]);
  }
  std::vector<float> out;
  auto push = [&out](Vec3 p, Vec3 n) { out.insert(out.end(), {p.x, p.y, p.z, n.x, n.y, n.z}); };
  if (flat) {
    out.reserve(mesh.indices.size() * 6);
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const Vec3 p0 = world[mesh.indices[t]], p1 = world[mesh.indices[t + 1]],
                 p2 = world[mesh.indices[t + 2]];
      const Vec3 n = fastshade::Normalize(fastshade::Cross(p1 - p0, p2 - p0));
      push(p0, n);
      push(p1, n);
      push(p2, n);
    }
  } else {
    out.reserve(world.size() * 6);
    for (size_t i = 0; i < world.size(); ++i) {
      const Vec3 n = i < mesh.normals.size() ? mesh.normals[i] : Vec3{};
      push(world[i], fastshade::Normalize(normalFromObject.TransformVector(n)));
    }
    *indices = mesh.indices;
  }
  return out;
}

GpuModel Upload(const fastshade::Scene& scene, const fastshade::Model& model, bool flat) {
  GpuModel gpu;
  gpu.material = &model.material;
  std::vector<uint32_t> indices;
  const std::vector<float> vertices = WorldVertices(scene, model, flat, &indices);
  gl::GenVertexArrays(1, &gpu.vao);
  gl::BindVertexArray(gpu.vao);
  gl::GenBuffers(1, &gpu.vbo);
  gl::BindBuffer(GL_ARRAY_BUFFER, gpu.vbo);
  gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(float)), vertices.data(),
                 GL_STATIC_DRAW);
  gl::EnableVertexAttribArray(0);
  gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  gl::EnableVertexAttribArray(1);
  gl::VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
  if (flat) {
    gpu.count = GLsizei(vertices.size() / 6);
  } else {
    gl::GenBuffers(1, &gpu.ibo);
    gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.ibo);  // recorded in the VAO
    gl::BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(uint32_t)),
                   indices.data(), GL_STATIC_DRAW);
    gpu.count = GLsizei(indices.size());
    gpu.indexed = true;
  }
  gl::BindVertexArray(0);
  CheckGl("uploading the meshes");
  return gpu;
}

// --- context ---------------------------------------------------------------------------------
struct Context {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // OSMesa's own colour buffer; we draw into an FBO
  std::string glslVersion;
};

Context CreateContext(int width, int height) {
  Context ctx;
  // clang-format off
  const int core[] = {OSMESA_FORMAT, OSMESA_RGBA,
                      OSMESA_DEPTH_BITS, 24,
                      OSMESA_STENCIL_BITS, 0,
                      OSMESA_ACCUM_BITS, 0,
                      OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                      OSMESA_CONTEXT_MAJOR_VERSION, 3,
                      OSMESA_CONTEXT_MINOR_VERSION, 3,
                      0};
  // clang-format on
  ctx.context = OSMesaCreateContextAttribs(core, nullptr);
  ctx.glslVersion = "330 core";
  if (ctx.context == nullptr) {
    // Older Mesa builds without core-profile OSMesa: a compatibility 3.0 context and GLSL 1.30,
    // which has noperspective, in/out and glBindFragDataLocation all the same.
    // clang-format off
    const int compat[] = {OSMESA_FORMAT, OSMESA_RGBA,
                          OSMESA_DEPTH_BITS, 24,
                          OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                          OSMESA_CONTEXT_MAJOR_VERSION, 3,
                          OSMESA_CONTEXT_MINOR_VERSION, 0,
                          0};
    // clang-format on
    ctx.context = OSMesaCreateContextAttribs(compat, nullptr);
    ctx.glslVersion = "130";
  }
  if (ctx.context == nullptr) throw Error("OSMesaCreateContextAttribs failed (no GL 3.x context)");
  ctx.buffer.resize(size_t(width) * size_t(height) * 4);
  if (!OSMesaMakeCurrent(ctx.context, ctx.buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    throw Error("OSMesaMakeCurrent failed");
  }
  LoadGl();
  return ctx;
}

struct Framebuffer {
  GLuint fbo = 0, color = 0, depth = 0;
};

Framebuffer CreateFramebuffer(int width, int height) {
  Framebuffer fb;
  gl::GenFramebuffers(1, &fb.fbo);
  gl::BindFramebuffer(GL_FRAMEBUFFER, fb.fbo);
  gl::GenRenderbuffers(1, &fb.color);
  gl::BindRenderbuffer(GL_RENDERBUFFER, fb.color);
  gl::RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fb.color);
  gl::GenRenderbuffers(1, &fb.depth);
  gl::BindRenderbuffer(GL_RENDERBUFFER, fb.depth);
  // A float depth buffer resolves depth as finely as fastshade's float z; 24-bit fixed point
  // is the fallback where a driver lacks it.
  gl::RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
  if (gl::GetError() != GL_NO_ERROR) {
    gl::RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  }
  gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fb.depth);
  const GLenum status = gl::CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char message[96];
    std::snprintf(message, sizeof message, "framebuffer incomplete (0x%04x)", unsigned(status));
    throw Error(message);
  }
  CheckGl("creating the framebuffer");
  return fb;
}

// --- rendering -------------------------------------------------------------------------------
struct Uniforms {
  GLint viewFromWorld, clipFromView, ambient, kd, ks, shininess, lightCount, lightL, lightH,
      lightColor;
};

void SetFrameUniforms(GLuint program, const fastshade::Scene& scene,
                      const fastshade::FrameCamera& camera, Uniforms* u) {
  auto loc = [program](const char* name) { return gl::GetUniformLocation(program, name); };
  *u = {loc("uViewFromWorld"),
        loc("uClipFromView"),
        loc("uAmbient"),
        loc("uKd"),
        loc("uKs"),
        loc("uShininess"),
        loc("uLightCount"),
        loc("uLightL"),
        loc("uLightH"),
        loc("uLightColor")};
  gl::UseProgram(program);
  // Mat4 is column-major m[col][row], GL's own layout: no transpose.
  gl::UniformMatrix4fv(u->viewFromWorld, 1, GL_FALSE, &camera.viewFromWorld.m[0][0]);
  gl::UniformMatrix4fv(u->clipFromView, 1, GL_FALSE, &camera.clipFromView.m[0][0]);
  std::vector<float> l, h, color;
  for (const fastshade::DirectionalLight& light : scene.lights) {
    const Vec3 ld = fastshade::Normalize(light.direction);
    const Vec3 hd = fastshade::Normalize(ld + camera.toViewer);
    l.insert(l.end(), {ld.x, ld.y, ld.z});
    h.insert(h.end(), {hd.x, hd.y, hd.z});
    color.insert(color.end(), {light.color.x, light.color.y, light.color.z});
  }
  const GLsizei count = GLsizei(scene.lights.size());
  gl::Uniform1i(u->lightCount, count);
  if (count > 0) {
    gl::Uniform3fv(u->lightL, count, l.data());
    gl::Uniform3fv(u->lightH, count, h.data());
    gl::Uniform3fv(u->lightColor, count, color.data());
  }
  CheckGl("setting the uniforms");
}

void DrawFrame(const fastshade::Scene& scene, const Uniforms& u,
               const std::vector<GpuModel>& models) {
  gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  // Each model separately, in scene order, with its material: the same draw order as fastshade,
  // so equal depths resolve the same way (GL_LESS keeps the first).
  for (const GpuModel& model : models) {
    const fastshade::Material& m = *model.material;
    const Vec3 ambient = fastshade::Mul(scene.ambient, m.ambient);
    gl::Uniform3fv(u.ambient, 1, &ambient.x);
    gl::Uniform3fv(u.kd, 1, &m.diffuse.x);
    gl::Uniform3fv(u.ks, 1, &m.specular.x);
    gl::Uniform1f(u.shininess, m.shininess);
    gl::BindVertexArray(model.vao);
    if (model.indexed) {
      gl::DrawElements(GL_TRIANGLES, model.count, GL_UNSIGNED_INT, nullptr);
    } else {
      gl::DrawArrays(GL_TRIANGLES, 0, model.count);
    }
  }
  gl::BindVertexArray(0);
}

fastshade::Image ReadBack(int width, int height) {
  std::vector<unsigned char> rgba(size_t(width) * size_t(height) * 4);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl::ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  CheckGl("glReadPixels");
  fastshade::Image image(width, height);
  // GL's row 0 is the bottom of the picture, the Image's row 0 its top.
  for (int y = 0; y < height; ++y) {
    const unsigned char* src = &rgba[size_t(height - 1 - y) * size_t(width) * 4];
    uint8_t* dst = image.Pixel(0, y);
    for (int x = 0; x < width; ++x) {
      dst[3 * x + 0] = src[4 * x + 0];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return image;
}

int Run(int argc, char** argv) {
  const Options options = ParseArgs(argc, argv);
  const fastshade::Scene scene = BuildScene(options);
  if (scene.width < 1 || scene.height < 1 || scene.width > fastshade::kMaxImageSide ||
      scene.height > fastshade::kMaxImageSide) {
    throw Error("image size " + std::to_string(scene.width) + "x" + std::to_string(scene.height) +
                " out of range");
  }
  if (scene.lights.size() > size_t(kMaxLights)) {
    throw Error("the llvmpipe reference supports at most " + std::to_string(kMaxLights) +
                " lights, the scene has " + std::to_string(scene.lights.size()));
  }
  const fastshade::FrameCamera camera = fastshade::ComputeFrameCamera(scene);

  // llvmpipe reads LP_NUM_THREADS when the screen is created, i.e. with the first context.
  if (options.threads > 0) setenv("LP_NUM_THREADS", std::to_string(options.threads).c_str(), 1);
  int threads = options.threads;
  if (threads == 0) {
    const char* env = std::getenv("LP_NUM_THREADS");
    threads = env ? std::atoi(env) : int(std::thread::hardware_concurrency());
  }

  Context ctx = CreateContext(scene.width, scene.height);
  const char* renderer = reinterpret_cast<const char*>(gl::GetString(GL_RENDERER));
  const char* version = reinterpret_cast<const char*>(gl::GetString(GL_VERSION));
  if (options.verbose) {
    std::fprintf(stderr, "GL_RENDERER: %s\nGL_VERSION: %s\nGLSL: %s\n", renderer ? renderer : "?",
                 version ? version : "?", ctx.glslVersion.c_str());
  }
  // The point of this program is llvmpipe: softpipe or a hardware driver would time and round
  // differently, so refuse rather than compare against the wrong thing.
  if (renderer == nullptr || std::strstr(renderer, "llvmpipe") == nullptr) {
    throw Error(std::string("GL_RENDERER is '") + (renderer ? renderer : "") + "', not llvmpipe");
  }

  const Framebuffer fb = CreateFramebuffer(scene.width, scene.height);
  const GLuint program = BuildProgram(ctx.glslVersion, scene);
  Uniforms uniforms;
  SetFrameUniforms(program, scene, camera, &uniforms);

  const bool flat = scene.shading.model == fastshade::ShadingModel::kFlat;
  std::vector<GpuModel> models;
  size_t triangles = 0;
  for (const fastshade::Model& model : scene.models) {
    models.push_back(Upload(scene, model, flat));
    triangles += model.mesh.TriangleCount();
  }

  gl::Viewport(0, 0, scene.width, scene.height);
  gl::ClearColor(scene.background.x, scene.background.y, scene.background.z, 1.0f);
  gl::ClearDepth(1.0);
  gl::Enable(GL_DEPTH_TEST);
  gl::DepthFunc(GL_LESS);
  gl::DepthMask(GL_TRUE);
  if (scene.cull == fastshade::CullMode::kBack) {
    gl::Enable(GL_CULL_FACE);
    gl::CullFace(GL_BACK);
  } else {
    gl::Disable(GL_CULL_FACE);
  }
  gl::FrontFace(GL_CCW);
  CheckGl("setting the state");

  if (options.frames <= 1) {
    DrawFrame(scene, uniforms, models);
    gl::Finish();
  } else {
    DrawFrame(scene, uniforms, models);  // warm-up: shader JIT, buffer residency
    gl::Finish();
    std::vector<double> ms;
    for (int f = 0; f < options.frames; ++f) {
      const auto start = std::chrono::steady_clock::now();
      DrawFrame(scene, uniforms, models);
      gl::Finish();
      const auto end = std::chrono::steady_clock::now();
      ms.push_back(std::chrono::duration<double, std::milli>(end - start).count());
    }
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    const size_t n = sorted.size();
    const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    std::printf(
        "{\"renderer\":\"llvmpipe\",\"frames\":%d,\"median_ms\":%.4f,\"min_ms\":%.4f,"
        "\"max_ms\":%.4f,\"threads\":%d,\"width\":%d,\"height\":%d,\"triangles\":%zu}\n",
        options.frames, median, sorted.front(), sorted.back(), threads, scene.width, scene.height,
        triangles);
    std::fflush(stdout);
  }
  CheckGl("drawing");

  if (!options.output.empty()) {
    fastshade::WriteImage(ReadBack(scene.width, scene.height), options.output);
  }

  for (GpuModel& model : models) {
    gl::DeleteVertexArrays(1, &model.vao);
    gl::DeleteBuffers(1, &model.vbo);
    if (model.ibo) gl::DeleteBuffers(1, &model.ibo);
  }
  gl::DeleteProgram(program);
  gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::DeleteFramebuffers(1, &fb.fbo);
  gl::DeleteRenderbuffers(1, &fb.color);
  gl::DeleteRenderbuffers(1, &fb.depth);
  OSMesaDestroyContext(ctx.context);
  return 0;
}

}  // namespace

// Mesa's OSMesa (22.x) keeps the framebuffers that OSMesaMakeCurrent creates in a global list
// it never frees; in the project's ASan build LeakSanitizer would fail every run for memory
// that is not ours. The sanitizer runtime calls this hook; other builds never do.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
// Errors stay one line on stderr, without LeakSanitizer's table of the suppressions used.
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fastshade_osmesa: %s\n", e.what());
    return 1;
  }
}
