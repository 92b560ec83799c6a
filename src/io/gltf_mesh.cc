// glTF 2.0 read directly (.gltf and .glb), after the prechecks of io/gltf_reader.cc:
// detail::LoadGltf. assimp 5.2.5's glTF 2 importer checks an accessor against its
// bufferView as count * stride, without the accessor's byteOffset, and so reads past a
// heap buffer when the offset pushes the last element over the view's end (the skin of
// tests/data/bad/assimp_gltf_overflow.gltf, a POSITION in test_gltf_reader.cc); it
// copies every buffer and accessor, and takes longer than the render of a big model.
// This reader checks every offset, stride and count it uses against the bytes that are
// there, and reads the accessors where they lie.
//
// The JSON is parsed with simdjson (DOM). What is read: the default scene's node
// hierarchy (matrix or translation/rotation/scale, instancing), each instanced mesh's
// primitives of mode TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN (points and lines are
// skipped), their POSITION, NORMAL and indices accessors (byteStride, every index type,
// sparse accessors, accessors without a bufferView, KHR_mesh_quantization's integer
// positions and normals, KHR_draco_mesh_compression through libdraco), and the buffers
// they use (the GLB's BIN chunk, base64 data URIs, files beside the .gltf). Nothing else
// (materials, skins, animations, images) is read, so it cannot stop a file from loading.
//
// The mesh is built as the assimp path builds it (io/assimp_reader.cc: CheckRawScene,
// MergeInstances), with assimp's own matrix and vector code for the node transforms
// (glTF2Importer's GetNodeTransform: I * T * R * S, or the matrix as it is) and the
// normals, so that the two give the same mesh bit for bit for every file they read the
// same way (tests/test_gltf_reader.cc holds them to it on every model of the corpus).
// Where they differ on purpose the test lists the file and why: integer
// (KHR_mesh_quantization) positions and normals, whose bytes assimp copies into floats;
// members assimp refuses that are never read here (materials, names, texture
// coordinates). And a file broken in a way assimp does not see is refused here: an
// accessor that does not fit its bufferView, a node with two parents (against the
// spec's "disjoint strict trees"; assimp makes an instance per path).

#include <assimp/types.h>  // aiMatrix4x4, aiQuaternion, aiVector3D with their inline operators
#include <fcntl.h>
#include <simdjson.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "fastshade/io.h"
#include "fastshade/mesh.h"
#include "geometry/weld.h"
#include "io/ai_vector.h"
#include "io/gltf_draco.h"
#include "io/model_reader.h"
#include "io/reader_util.h"
#include "util/fresh_memory.h"
#include "util/parallel.h"

namespace fastshade::detail {

namespace {

using io::Fail;
using io::OneLine;
using io::Str;
using simdjson::dom::element;

// glTF's componentType values.
constexpr uint32_t kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
                   kFloat = 5126;
// Primitive modes that make triangles.
constexpr uint64_t kTriangles = 4, kTriangleStrip = 5, kTriangleFan = 6;

uint32_t ComponentSize(uint32_t componentType) {
  switch (componentType) {
    case kByte:
    case kUnsignedByte:
      return 1;
    case kShort:
    case kUnsignedShort:
      return 2;
    case kUnsignedInt:
    case kFloat:
      return 4;
    default:
      return 0;
  }
}

uint32_t ComponentCount(std::string_view type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

std::string TypeName(uint32_t components) {
  switch (components) {
    case 1:
      return "SCALAR";
    case 2:
      return "VEC2";
    case 3:
      return "VEC3";
    default:
      return Str(components) + " components";
  }
}

// Whether `count` elements of `size` bytes, `stride` apart, from byte `offset` fit in
// `length` bytes; without overflow for any 64-bit values.
bool Fits(uint64_t offset, uint64_t stride, uint64_t count, uint64_t size, uint64_t length) {
  if (count == 0) return offset <= length;
  if (offset > length || size > length - offset) return false;
  const uint64_t room = length - offset - size;  // for the steps after the first element
  return stride == 0 || count - 1 <= room / stride;
}

// The most vertices the triangle budget lets a model use: three per triangle (and a
// strip's or fan's first two), saturating for an unlimited budget.
uint64_t VertexLimit(const LoadOptions& options, uint64_t primitives) {
  const uint64_t t = options.max_triangles;
  if (t > (UINT64_MAX - 2 * primitives) / 3) return UINT64_MAX;
  return 3 * t + 2 * primitives;
}

// What a message names before its problem: "glTF accessor 3", "glTF mesh 0 primitive 1".
struct Where {
  const std::string& path;
  std::string what;
  [[noreturn]] void Fail(const std::string& problem) const { io::Fail(path, what + " " + problem); }
};

std::optional<element> Member(element object, std::string_view key) {
  element value;
  if (object.at_key(key).get(value) != simdjson::SUCCESS) return std::nullopt;
  return value;
}

std::optional<uint64_t> OptionalUint(const Where& where, element object, std::string_view key) {
  const std::optional<element> value = Member(object, key);
  if (!value) return std::nullopt;
  uint64_t v;
  if (value->get_uint64().get(v) != simdjson::SUCCESS) {
    where.Fail("has a '" + std::string(key) + "' that is not a non-negative integer");
  }
  return v;
}

uint64_t RequiredUint(const Where& where, element object, std::string_view key) {
  const std::optional<uint64_t> v = OptionalUint(where, object, key);
  if (!v) where.Fail("has no '" + std::string(key) + "'");
  return *v;
}

std::optional<std::string_view> OptionalString(const Where& where, element object, std::string_view key) {
  const std::optional<element> value = Member(object, key);
  if (!value) return std::nullopt;
  std::string_view s;
  if (value->get_string().get(s) != simdjson::SUCCESS) {
    where.Fail("has a '" + std::string(key) + "' that is not a string");
  }
  return s;
}

bool OptionalBool(const Where& where, element object, std::string_view key) {
  const std::optional<element> value = Member(object, key);
  if (!value) return false;
  bool b;
  if (value->get_bool().get(b) != simdjson::SUCCESS) {
    where.Fail("has a '" + std::string(key) + "' that is not true or false");
  }
  return b;
}

// The number as assimp's glTF 2 importer takes it: the JSON value as a double (an
// integer converted to one, so "-0" is +0 as in rapidjson), then rounded to float.
float NumberAsFloat(element value, bool* ok) {
  int64_t i;
  uint64_t u;
  double d;
  if (value.get_int64().get(i) == simdjson::SUCCESS) return static_cast<float>(static_cast<double>(i));
  if (value.get_uint64().get(u) == simdjson::SUCCESS) return static_cast<float>(static_cast<double>(u));
  if (value.get_double().get(d) == simdjson::SUCCESS) return static_cast<float>(d);
  *ok = false;
  return 0.0f;
}

// A member that must be an array of exactly n numbers; false when absent.
bool ReadNumbers(const Where& where, element object, std::string_view key, float* out, size_t n) {
  const std::optional<element> value = Member(object, key);
  if (!value) return false;
  simdjson::dom::array array;
  bool ok = value->get_array().get(array) == simdjson::SUCCESS && array.size() == n;
  size_t i = 0;
  for (element e : array) {
    if (!ok || i >= n) break;
    out[i++] = NumberAsFloat(e, &ok);
  }
  if (!ok) where.Fail("has a '" + std::string(key) + "' that is not " + Str(n) + " numbers");
  return true;
}

// The elements of a top-level array ("accessors", "nodes", ...), empty when absent: the
// DOM's arrays are lists, so an index is looked up here, not by walking the array.
std::vector<element> TopLevelArray(const std::string& path, element root, std::string_view key) {
  std::vector<element> out;
  const std::optional<element> value = Member(root, key);
  if (!value) return out;
  simdjson::dom::array array;
  if (value->get_array().get(array) != simdjson::SUCCESS) {
    Fail(path, "glTF '" + std::string(key) + "' is not an array");
  }
  out.reserve(array.size());
  for (element e : array) out.push_back(e);
  return out;
}

// Bytes that are not initialized first, advised for transparent huge pages: they are
// fresh memory about to be filled by a read, whose page faults by 4 KiB pages cost more
// than the read (util/fresh_memory.h).
struct FreshBytes {
  std::unique_ptr<uint8_t[]> data;
  size_t size = 0;
  explicit FreshBytes(size_t n = 0, size_t padding = 0) : data(new uint8_t[n + padding + 1]), size(n) {
    AdviseHugePages(data.get(), n);
    std::memset(data.get() + n, 0, padding + 1);
  }
};

// A regular file, opened non-blocking (a FIFO beside the model cannot hang the load) and
// read with pread where it is needed: a GLB's BIN chunk and a .bin file hold the
// textures as well, which are never read.
class OpenFile {
 public:
  // 0, or the errno of a failed open or fstat, or ENODEV for a file that is not regular.
  int Open(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd_ < 0) return errno;
    struct stat st {};
    if (::fstat(fd_, &st) != 0) return errno;
    if (!S_ISREG(st.st_mode)) return ENODEV;
    size_ = static_cast<uint64_t>(st.st_size);
    return 0;
  }
  ~OpenFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  OpenFile() = default;
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;

  uint64_t size() const { return size_; }

  // Bytes [offset, offset + n) into `out`; false when the file has fewer (it changed
  // after it was opened) or cannot be read.
  bool Read(uint64_t offset, size_t n, uint8_t* out) const {
    size_t done = 0;
    while (done < n) {
      const ssize_t got = ::pread(fd_, out + done, n - done, static_cast<off_t>(offset + done));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      done += static_cast<size_t>(got);
    }
    return true;
  }

 private:
  int fd_ = -1;
  uint64_t size_ = 0;
};

// Standard base64 (RFC 4648), with or without its '=' padding; false on any other byte.
bool DecodeBase64(std::string_view text, std::vector<uint8_t>* out) {
  static constexpr auto kTable = [] {
    std::array<int8_t, 256> t{};
    t.fill(-1);
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(alphabet[i])] = static_cast<int8_t>(i);
    return t;
  }();
  while (!text.empty() && text.back() == '=') text.remove_suffix(1);
  if (text.size() % 4 == 1) return false;
  out->resize(text.size() / 4 * 3 + (text.size() % 4 == 0 ? 0 : text.size() % 4 - 1));
  uint8_t* to = out->data();
  size_t i = 0;
  uint32_t bits = 0;
  int have = 0;
  for (; i < text.size(); ++i) {
    const int8_t v = kTable[static_cast<unsigned char>(text[i])];
    if (v < 0) return false;
    bits = (bits << 6) | static_cast<uint32_t>(v);
    have += 6;
    if (have >= 8) {
      have -= 8;
      *to++ = static_cast<uint8_t>(bits >> have);
    }
  }
  return true;
}

// An accessor's elements where they lie: element i starts at data + i * stride.
struct AccessorView {
  const uint8_t* data = nullptr;
  size_t stride = 0;
  uint64_t count = 0;
  uint32_t componentType = 0;
  uint32_t components = 0;
  bool normalized = false;
};

// What a primitive of a triangle mode contributes, its accessors checked.
struct Primitive {
  uint64_t mode = kTriangles;
  AccessorView positions;
  std::optional<AccessorView> normals;  // only with one per position (assimp ignores others)
  std::optional<AccessorView> indices;
  std::string where;  // "glTF mesh 0 primitive 1", for messages
  std::optional<uint64_t> material;  // its "material", where that is an index
  // Filled on first use: whether every normal is usable (MergeInstances' UsableNormals).
  std::optional<bool> usableNormals;

  uint64_t Corners() const { return indices ? indices->count : positions.count; }
  // assimp's face count before it drops faces with an index out of range.
  uint64_t NominalTriangles() const {
    const uint64_t n = Corners();
    return mode == kTriangles ? n / 3 : (n >= 3 ? n - 2 : 0);
  }
};

// One reference to a mesh, with its node's accumulated transform.
struct Instance {
  uint64_t mesh;
  aiMatrix4x4 transform;
};

class GltfFile {
 public:
  GltfFile(const std::string& path, const LoadOptions& options) : path_(path), options_(options) {}

  // Parses the file; false when it is not glTF 2 (the caller hands it to assimp).
  bool Open();
  std::vector<Instance> CollectInstances();
  std::vector<Primitive>& MeshPrimitives(uint64_t mesh);
  const std::string& path() const { return path_; }
  uint64_t MaterialCount() const { return materials_.size(); }
  // Material `index` as Blinn-Phong (docs/scene-format.md, "Materials from model files"):
  // pbrMetallicRoughness.baseColorFactor (white where absent) as ambient and diffuse, the
  // default material's specular; nullopt where the material or its factor has the wrong
  // type (the precheck warned: io/gltf_reader.cc).
  std::optional<Material> ReadMaterial(uint64_t index) const;
  // Whether a mesh read so far had points or lines (modes 0 to 3), which are skipped.
  bool SkippedPointsOrLines() const { return skippedPointsOrLines_; }

 private:
  struct BufferSource;
  const BufferSource& Buffer(uint64_t index);
  std::span<const uint8_t> BufferView(uint64_t index, const Where& user);
  AccessorView Accessor(uint64_t index, const Where& user);
  AccessorView AccessorLayout(uint64_t index, const Where& user);
  Primitive ReadPrimitive(uint64_t mesh, uint64_t p, element json);
  void ReadDracoPrimitive(element json, element draco, element attributes, Primitive* prim);
  aiMatrix4x4 NodeTransform(uint64_t node);
  element Object(const std::vector<element>& array, uint64_t index, const std::string& what, const Where& user);
  const uint8_t* Keep(std::vector<uint8_t> bytes);

  // Where a buffer's bytes are: decoded from its data uri, or a part of a file.
  struct BufferSource {
    std::span<const uint8_t> memory;
    const OpenFile* file = nullptr;
    uint64_t offset = 0, length = 0;
    std::string name;  // the file, for messages
  };

  const std::string& path_;
  const LoadOptions& options_;
  bool glb_ = false;
  uint64_t binOffset_ = 0, binLength_ = 0;  // the GLB's BIN chunk, when binOffset_ > 0
  simdjson::dom::parser parser_;
  element root_;
  std::vector<element> accessors_, bufferViews_, buffers_, meshes_, nodes_, scenes_, materials_;
  std::vector<std::optional<BufferSource>> bufferSources_;
  std::vector<std::optional<std::span<const uint8_t>>> viewBytes_;
  std::vector<std::optional<AccessorView>> accessorViews_;
  std::vector<std::optional<std::vector<Primitive>>> meshPrimitives_;
  bool skippedPointsOrLines_ = false;
  // The model (first) and the files beside it, open while the load runs; the bufferViews
  // read from them, decoded data URIs, sparse and draco accessors: owned here, read in
  // place through the views. Deques, so what is kept never moves.
  std::deque<OpenFile> files_;
  std::deque<FreshBytes> blocks_;
  std::deque<std::vector<uint8_t>> kept_;
};

const uint8_t* GltfFile::Keep(std::vector<uint8_t> bytes) {
  kept_.push_back(std::move(bytes));
  return kept_.back().data();
}

bool GltfFile::Open() {
  OpenFile& file = files_.emplace_back();
  if (const int error = file.Open(path_); error != 0) {
    Fail(path_, error == ENODEV ? std::string("is not a regular file")
                                : "cannot open (" + std::string(std::strerror(error)) + ")");
  }
  const uint64_t size = file.size();
  uint8_t head[20] = {};
  if (!file.Read(0, std::min<uint64_t>(size, sizeof head), head)) Fail(path_, "read error");
  auto u32 = [](const uint8_t* at) {
    uint32_t v;
    std::memcpy(&v, at, 4);
    return v;
  };
  uint64_t jsonOffset = 0, jsonLength = size;
  if (size >= 4 && std::memcmp(head, "glTF", 4) == 0) {
    glb_ = true;
    if (size < 20) Fail(path_, "malformed GLB: no JSON chunk");
    // A version 1 GLB is KHR_binary_glTF, which assimp's glTF 1 importer reads.
    if (u32(head + 4) != 2) return false;
    if (u32(head + 8) != size) {
      Fail(path_, "malformed GLB: header says " + Str(u32(head + 8)) + " bytes, the file has " + Str(size));
    }
    jsonOffset = 20;
    jsonLength = u32(head + 12);
    if (u32(head + 16) != 0x4E4F534Au) Fail(path_, "malformed GLB: the first chunk is not JSON");
    if (20 + jsonLength > size) Fail(path_, "malformed GLB: the JSON chunk runs past the end of the file");
    // The BIN chunk, if any, follows at the next 4-byte boundary; other chunk types are
    // to be ignored (glTF 2.0, GLB file format).
    const uint64_t next = 20 + (jsonLength + 3) / 4 * 4;
    uint8_t chunk[8];
    if (next + 8 <= size && file.Read(next, 8, chunk) && u32(chunk + 4) == 0x004E4942u) {
      binOffset_ = next + 8;
      binLength_ = u32(chunk);
      if (binOffset_ + binLength_ > size) Fail(path_, "malformed GLB: the BIN chunk runs past the end of the file");
    }
  }
  {
    // Read with simdjson's padding, so that it parses in place; the DOM keeps its own
    // copy of the strings (data URIs included).
    const FreshBytes json(jsonLength, simdjson::SIMDJSON_PADDING);
    if (!file.Read(jsonOffset, jsonLength, json.data.get())) Fail(path_, "read error");
    const auto error = parser_.parse(json.data.get(), jsonLength, /*realloc_if_needed=*/false).get(root_);
    if (error != simdjson::SUCCESS) Fail(path_, std::string("malformed glTF JSON: ") + simdjson::error_message(error));
  }
  if (root_.type() != simdjson::dom::element_type::OBJECT) Fail(path_, "malformed glTF JSON: not an object");
  // asset.version says which glTF this is; anything but 2.x (glTF 1.0, or no version) is
  // assimp's, which also words its errors.
  const std::optional<element> asset = Member(root_, "asset");
  std::string_view version;
  if (!asset || !Member(*asset, "version") || (*asset)["version"].get_string().get(version) != simdjson::SUCCESS ||
      version.empty() || version[0] != '2') {
    return false;
  }
  accessors_ = TopLevelArray(path_, root_, "accessors");
  bufferViews_ = TopLevelArray(path_, root_, "bufferViews");
  buffers_ = TopLevelArray(path_, root_, "buffers");
  meshes_ = TopLevelArray(path_, root_, "meshes");
  nodes_ = TopLevelArray(path_, root_, "nodes");
  scenes_ = TopLevelArray(path_, root_, "scenes");
  // Materials never stop a load: a "materials" that is not an array is none.
  if (const std::optional<element> materials = Member(root_, "materials");
      materials && materials->type() == simdjson::dom::element_type::ARRAY)
    for (element m : materials->get_array()) materials_.push_back(m);
  bufferSources_.resize(buffers_.size());
  viewBytes_.resize(bufferViews_.size());
  accessorViews_.resize(accessors_.size());
  meshPrimitives_.resize(meshes_.size());
  return true;
}

// array[index] as a JSON object, or a message from `user` naming what it looked for.
element GltfFile::Object(const std::vector<element>& array, uint64_t index, const std::string& what,
                         const Where& user) {
  if (index >= array.size()) {
    user.Fail("names " + what + " " + Str(index) + ", the file has " + Str(array.size()));
  }
  if (array[index].type() != simdjson::dom::element_type::OBJECT) {
    Fail(path_, "glTF " + what + " " + Str(index) + " is not an object");
  }
  return array[index];
}

// Where buffer `index` is, its byteLength checked against what is there.
const GltfFile::BufferSource& GltfFile::Buffer(uint64_t index) {
  if (bufferSources_[index]) return *bufferSources_[index];
  const Where where{path_, "glTF buffer " + Str(index)};
  const element json = buffers_[index];
  const uint64_t length = RequiredUint(where, json, "byteLength");
  const std::optional<std::string_view> uri = OptionalString(where, json, "uri");
  BufferSource source;
  source.length = length;
  if (!uri) {
    // The GLB's own buffer: the first, without a uri, is the BIN chunk.
    if (!glb_ || index != 0) where.Fail("has no uri");
    if (length > binLength_) {
      where.Fail("claims " + Str(length) + " bytes, the GLB's BIN chunk has " + Str(binLength_));
    }
    source.file = &files_.front();
    source.offset = binOffset_;
    source.name = path_;
  } else if (uri->substr(0, 5) == "data:") {
    const size_t comma = uri->find(',');
    if (comma == std::string_view::npos || comma < 12 || uri->substr(comma - 7, 7) != ";base64") {
      where.Fail("has a data uri that is not base64");
    }
    std::vector<uint8_t> bytes;
    if (!DecodeBase64(uri->substr(comma + 1), &bytes)) where.Fail("has a malformed base64 data uri");
    if (bytes.size() < length) {
      where.Fail("claims " + Str(length) + " bytes, its data uri holds " + Str(bytes.size()));
    }
    kept_.push_back(std::move(bytes));
    source.memory = std::span<const uint8_t>(kept_.back().data(), length);
  } else {
    // A file beside the model: the precheck (CheckBufferUris) allows none outside the
    // model's directory.
    source.name = (std::filesystem::path(path_).parent_path() / std::string(*uri)).string();
    const std::string quoted = "\"" + OneLine(*uri) + "\"";
    OpenFile& file = files_.emplace_back();
    if (const int error = file.Open(source.name); error != 0) {
      where.Fail(error == ENODEV ? "file " + quoted + " is not a regular file"
                                 : "could not open referenced file " + quoted + " (" + std::strerror(error) + ")");
    }
    if (file.size() < length) {
      where.Fail("claims " + Str(length) + " bytes, its file " + quoted + " has " + Str(file.size()));
    }
    source.file = &file;
  }
  bufferSources_[index] = std::move(source);
  return *bufferSources_[index];
}

// The bytes of bufferView `index`, checked against its buffer; read from the file on
// first use (once, however many accessors share the view).
std::span<const uint8_t> GltfFile::BufferView(uint64_t index, const Where& user) {
  const element json = Object(bufferViews_, index, "bufferView", user);
  if (viewBytes_[index]) return *viewBytes_[index];
  const Where where{path_, "glTF bufferView " + Str(index)};
  const uint64_t buffer = RequiredUint(where, json, "buffer");
  const uint64_t offset = OptionalUint(where, json, "byteOffset").value_or(0);
  const uint64_t length = RequiredUint(where, json, "byteLength");
  Object(buffers_, buffer, "buffer", where);
  const BufferSource& source = Buffer(buffer);
  if (!Fits(offset, 0, 1, length, source.length)) {
    where.Fail("(" + Str(length) + " bytes from byte " + Str(offset) + ") does not fit in buffer " + Str(buffer) +
               " (" + Str(source.length) + " bytes)");
  }
  std::span<const uint8_t> bytes;
  if (source.file == nullptr) {
    bytes = source.memory.subspan(offset, length);
  } else {
    FreshBytes& block = blocks_.emplace_back(length);
    if (!source.file->Read(source.offset + offset, length, block.data.get())) {
      where.Fail("cannot be read from " + OneLine(source.name) + " (the file changed while it was read)");
    }
    bytes = std::span<const uint8_t>(block.data.get(), length);
  }
  viewBytes_[index] = bytes;
  return bytes;
}

// The accessor's type and count, without its data (what a draco primitive's accessors
// describe: the data is the decoder's).
AccessorView GltfFile::AccessorLayout(uint64_t index, const Where& user) {
  const element json = Object(accessors_, index, "accessor", user);
  const Where where{path_, "glTF accessor " + Str(index)};
  AccessorView view;
  view.componentType =
      static_cast<uint32_t>(std::min<uint64_t>(RequiredUint(where, json, "componentType"), 0xffffffff));
  if (ComponentSize(view.componentType) == 0) where.Fail("has an unknown componentType " + Str(view.componentType));
  const std::optional<std::string_view> type = OptionalString(where, json, "type");
  if (!type) where.Fail("has no 'type'");
  view.components = ComponentCount(*type);
  if (view.components == 0) where.Fail("has an unknown type '" + OneLine(*type) + "'");
  view.count = RequiredUint(where, json, "count");
  if (view.count == 0) where.Fail("has a count of 0");
  view.normalized = OptionalBool(where, json, "normalized");
  return view;
}

AccessorView GltfFile::Accessor(uint64_t index, const Where& user) {
  if (index < accessorViews_.size() && accessorViews_[index]) return *accessorViews_[index];
  AccessorView view = AccessorLayout(index, user);
  const element json = accessors_[index];
  const Where where{path_, "glTF accessor " + Str(index)};
  const uint64_t elementSize = uint64_t{ComponentSize(view.componentType)} * view.components;
  const std::optional<uint64_t> bufferView = OptionalUint(where, json, "bufferView");
  const std::optional<element> sparse = Member(json, "sparse");
  if (bufferView) {
    const std::span<const uint8_t> bytes = BufferView(*bufferView, where);
    const uint64_t offset = OptionalUint(where, json, "byteOffset").value_or(0);
    const uint64_t stride =
        OptionalUint(Where{path_, "glTF bufferView " + Str(*bufferView)}, bufferViews_[*bufferView], "byteStride")
            .value_or(0);
    if (stride != 0 && stride < elementSize) {
      where.Fail("has elements of " + Str(elementSize) + " bytes, more than its bufferView's byteStride " +
                 Str(stride));
    }
    view.stride = stride != 0 ? stride : elementSize;
    if (!Fits(offset, view.stride, view.count, elementSize, bytes.size())) {
      where.Fail("(" + Str(view.count) + " elements of " + Str(elementSize) + " bytes, " + Str(view.stride) +
                 " apart, from byte " + Str(offset) + ") does not fit in bufferView " + Str(*bufferView) + " (" +
                 Str(bytes.size()) + " bytes)");
    }
    view.data = bytes.data() + offset;
  }
  if (sparse || !bufferView) {
    // Made dense here: the base (zeros without a bufferView), then the sparse values.
    // Its size comes from the count alone, so the count is held to the triangle budget
    // first: no triangle uses more than 3 elements of an accessor.
    const uint64_t limit = VertexLimit(options_, 1);
    if (view.count > limit) {
      where.Fail("claims " + Str(view.count) + " elements without the data for them, more than the limit of " +
                 Str(options_.max_triangles) + " triangles could use");
    }
    std::vector<uint8_t> dense(view.count * elementSize);
    for (uint64_t i = 0; view.data != nullptr && i < view.count; ++i) {
      std::memcpy(dense.data() + i * elementSize, view.data + i * view.stride, elementSize);
    }
    if (sparse) {
      const Where sparseWhere{path_, where.what + " sparse"};
      const uint64_t count = RequiredUint(sparseWhere, *sparse, "count");
      if (count == 0 || count > view.count) {
        sparseWhere.Fail("count " + Str(count) + " is not in 1.." + Str(view.count));
      }
      const std::optional<element> indices = Member(*sparse, "indices");
      const std::optional<element> values = Member(*sparse, "values");
      if (!indices || !values) sparseWhere.Fail("has no indices or no values");
      const Where indicesWhere{path_, sparseWhere.what + " indices"};
      const Where valuesWhere{path_, sparseWhere.what + " values"};
      const uint32_t indexType =
          static_cast<uint32_t>(std::min<uint64_t>(RequiredUint(indicesWhere, *indices, "componentType"), 0xffffffff));
      if (indexType != kUnsignedByte && indexType != kUnsignedShort && indexType != kUnsignedInt) {
        indicesWhere.Fail("have componentType " + Str(indexType) + ", not an unsigned integer type");
      }
      const uint64_t indexSize = ComponentSize(indexType);
      const std::span<const uint8_t> indexBytes =
          BufferView(RequiredUint(indicesWhere, *indices, "bufferView"), indicesWhere);
      const uint64_t indexOffset = OptionalUint(indicesWhere, *indices, "byteOffset").value_or(0);
      const std::span<const uint8_t> valueBytes =
          BufferView(RequiredUint(valuesWhere, *values, "bufferView"), valuesWhere);
      const uint64_t valueOffset = OptionalUint(valuesWhere, *values, "byteOffset").value_or(0);
      if (!Fits(indexOffset, indexSize, count, indexSize, indexBytes.size())) {
        indicesWhere.Fail("(" + Str(count) + " of " + Str(indexSize) + " bytes) do not fit in their bufferView");
      }
      if (!Fits(valueOffset, elementSize, count, elementSize, valueBytes.size())) {
        valuesWhere.Fail("(" + Str(count) + " of " + Str(elementSize) + " bytes) do not fit in their bufferView");
      }
      for (uint64_t k = 0; k < count; ++k) {
        uint32_t target = 0;
        std::memcpy(&target, indexBytes.data() + indexOffset + k * indexSize, indexSize);  // little-endian
        if (target >= view.count) {
          indicesWhere.Fail("include " + Str(target) + ", out of range (count " + Str(view.count) + ")");
        }
        std::memcpy(dense.data() + uint64_t{target} * elementSize, valueBytes.data() + valueOffset + k * elementSize,
                    elementSize);
      }
    }
    view.stride = elementSize;
    view.data = Keep(std::move(dense));
  }
  accessorViews_[index] = view;
  return view;
}

// glTF2Importer's GetNodeTransform: the matrix as it is (column-major in the file), or
// I * T * R * S with assimp's matrix code, each factor only when given.
aiMatrix4x4 GltfFile::NodeTransform(uint64_t node) {
  const Where where{path_, "glTF node " + Str(node)};
  const element json = nodes_[node];
  aiMatrix4x4 m;
  float v[16];
  if (ReadNumbers(where, json, "matrix", v, 16)) {
    m.a1 = v[0], m.b1 = v[1], m.c1 = v[2], m.d1 = v[3];
    m.a2 = v[4], m.b2 = v[5], m.c2 = v[6], m.d2 = v[7];
    m.a3 = v[8], m.b3 = v[9], m.c3 = v[10], m.d3 = v[11];
    m.a4 = v[12], m.b4 = v[13], m.c4 = v[14], m.d4 = v[15];
    return m;
  }
  if (ReadNumbers(where, json, "translation", v, 3)) {
    aiMatrix4x4 t;
    aiMatrix4x4::Translation(aiVector3D(v[0], v[1], v[2]), t);
    m = m * t;
  }
  if (ReadNumbers(where, json, "rotation", v, 4)) {
    aiQuaternion rotation;
    rotation.x = v[0], rotation.y = v[1], rotation.z = v[2], rotation.w = v[3];
    m = m * aiMatrix4x4(rotation.GetMatrix());
  }
  if (ReadNumbers(where, json, "scale", v, 3)) {
    aiMatrix4x4 s;
    aiMatrix4x4::Scaling(aiVector3D(v[0], v[1], v[2]), s);
    m = m * s;
  }
  return m;
}

// The default scene's mesh references in the order the assimp path visits them
// (io/assimp_reader.cc, CollectInstances): depth first, a node's mesh before its
// children, children in file order. One root node is the scene's root, as in
// glTF2Importer; several hang under an identity root, whose product is computed too
// (I * M is not M bit for bit when M holds -0 or infinities).
std::vector<Instance> GltfFile::CollectInstances() {
  const Where file{path_, "glTF"};
  const uint64_t sceneIndex = OptionalUint(file, root_, "scene").value_or(0);
  if (sceneIndex >= scenes_.size()) {
    Fail(path_, scenes_.empty()
                    ? std::string("glTF file has no scene")
                    : "glTF 'scene' " + Str(sceneIndex) + " names no scene (the file has " + Str(scenes_.size()) + ")");
  }
  const Where sceneWhere{path_, "glTF scene " + Str(sceneIndex)};
  const element scene = Object(scenes_, sceneIndex, "scene", file);
  std::vector<uint64_t> roots;
  if (const std::optional<element> nodes = Member(scene, "nodes")) {
    simdjson::dom::array array;
    if (nodes->get_array().get(array) != simdjson::SUCCESS) sceneWhere.Fail("has 'nodes' that are not an array");
    for (element e : array) {
      uint64_t n;
      if (e.get_uint64().get(n) != simdjson::SUCCESS) sceneWhere.Fail("has a node that is not an index");
      Object(nodes_, n, "node", sceneWhere);
      roots.push_back(n);
    }
  }
  std::vector<Instance> instances;
  std::vector<uint8_t> seen(nodes_.size(), 0);
  std::vector<std::pair<uint64_t, aiMatrix4x4>> stack;
  const aiMatrix4x4 identity;
  if (roots.size() == 1) {
    stack.emplace_back(roots[0], NodeTransform(roots[0]));
  } else {
    for (size_t i = roots.size(); i-- > 0;) stack.emplace_back(roots[i], identity * NodeTransform(roots[i]));
  }
  while (!stack.empty()) {
    const auto [node, transform] = stack.back();
    stack.pop_back();
    const Where where{path_, "glTF node " + Str(node)};
    // A node in two places (two parents, or its own ancestor) is against the spec's
    // "disjoint strict trees", and a chain of such nodes doubles the instances per step.
    if (seen[node]) where.Fail("is reached twice from scene " + Str(sceneIndex) + " (a node has one parent at most)");
    seen[node] = 1;
    const element json = nodes_[node];
    if (const std::optional<uint64_t> mesh = OptionalUint(where, json, "mesh")) {
      Object(meshes_, *mesh, "mesh", where);
      instances.push_back({*mesh, transform});
    }
    if (const std::optional<element> children = Member(json, "children")) {
      simdjson::dom::array array;
      if (children->get_array().get(array) != simdjson::SUCCESS) where.Fail("has 'children' that are not an array");
      std::vector<uint64_t> ids;
      for (element e : array) {
        uint64_t child;
        if (e.get_uint64().get(child) != simdjson::SUCCESS) where.Fail("has a child that is not an index");
        Object(nodes_, child, "node", where);
        ids.push_back(child);
      }
      for (size_t i = ids.size(); i-- > 0;) stack.emplace_back(ids[i], transform * NodeTransform(ids[i]));
    }
  }
  return instances;
}

std::vector<Primitive>& GltfFile::MeshPrimitives(uint64_t mesh) {
  if (meshPrimitives_[mesh]) return *meshPrimitives_[mesh];
  const Where where{path_, "glTF mesh " + Str(mesh)};
  simdjson::dom::array array;
  if (meshes_[mesh]["primitives"].get_array().get(array) != simdjson::SUCCESS) where.Fail("has no primitives array");
  std::vector<Primitive> primitives;
  uint64_t p = 0;
  for (element json : array) {
    const Where primWhere{path_, where.what + " primitive " + Str(p)};
    if (json.type() != simdjson::dom::element_type::OBJECT) primWhere.Fail("is not an object");
    // Points, lines and unknown modes make no triangles: skipped, as SortByPType leaves
    // them out of the assimp path's mesh.
    const uint64_t mode = OptionalUint(primWhere, json, "mode").value_or(kTriangles);
    if (mode == kTriangles || mode == kTriangleStrip || mode == kTriangleFan) {
      primitives.push_back(ReadPrimitive(mesh, p, json));
    } else if (mode < kTriangles) {
      skippedPointsOrLines_ = true;
    }
    ++p;
  }
  meshPrimitives_[mesh] = std::move(primitives);
  return *meshPrimitives_[mesh];
}

std::optional<Material> GltfFile::ReadMaterial(uint64_t index) const {
  const element material = materials_[index];
  if (material.type() != simdjson::dom::element_type::OBJECT) return std::nullopt;
  double rgba[4] = {1, 1, 1, 1};
  if (const std::optional<element> pbr = Member(material, "pbrMetallicRoughness")) {
    if (pbr->type() != simdjson::dom::element_type::OBJECT) return std::nullopt;
    if (const std::optional<element> factor = Member(*pbr, "baseColorFactor")) {
      simdjson::dom::array values;
      if (factor->get_array().get(values) != simdjson::SUCCESS || values.size() != 4) return std::nullopt;
      size_t k = 0;
      for (element v : values)
        if (v.get_double().get(rgba[k++]) != simdjson::SUCCESS || !std::isfinite(rgba[k - 1])) return std::nullopt;
    }
  }
  Material m;
  m.diffuse = m.ambient = {float(std::clamp(rgba[0], 0.0, 1.0)), float(std::clamp(rgba[1], 0.0, 1.0)),
                           float(std::clamp(rgba[2], 0.0, 1.0))};
  return m;
}

Primitive GltfFile::ReadPrimitive(uint64_t mesh, uint64_t p, element json) {
  Primitive prim;
  prim.where = "glTF mesh " + Str(mesh) + " primitive " + Str(p);
  if (const std::optional<element> material = Member(json, "material")) {
    uint64_t index;
    if (material->get_uint64().get(index) == simdjson::SUCCESS) prim.material = index;
  }
  const Where where{path_, prim.where};
  prim.mode = OptionalUint(where, json, "mode").value_or(kTriangles);
  const std::optional<element> attributes = Member(json, "attributes");
  if (!attributes || attributes->type() != simdjson::dom::element_type::OBJECT) where.Fail("has no attributes");
  if (!Member(*attributes, "POSITION")) where.Fail("has no POSITION attribute");
  std::optional<element> draco;
  if (const std::optional<element> extensions = Member(json, "extensions")) {
    draco = Member(*extensions, "KHR_draco_mesh_compression");
  }
  if (draco) {
    ReadDracoPrimitive(json, *draco, *attributes, &prim);
  } else {
    prim.positions = Accessor(RequiredUint(where, *attributes, "POSITION"), where);
    if (const std::optional<uint64_t> normal = OptionalUint(where, *attributes, "NORMAL")) {
      prim.normals = Accessor(*normal, where);
    }
    if (const std::optional<uint64_t> indices = OptionalUint(where, json, "indices")) {
      prim.indices = Accessor(*indices, where);
    }
  }
  const AccessorView& pos = prim.positions;
  if (pos.components != 3) where.Fail("has POSITION of type " + TypeName(pos.components) + ", not VEC3");
  if (pos.componentType == kUnsignedInt) where.Fail("has POSITION of unsigned int components");
  if (prim.normals) {
    const AccessorView& n = *prim.normals;
    if (n.components != 3) where.Fail("has NORMAL of type " + TypeName(n.components) + ", not VEC3");
    if (n.componentType != kFloat && !((n.componentType == kByte || n.componentType == kShort) && n.normalized)) {
      where.Fail("has NORMAL that is neither float nor normalized byte or short");
    }
    // glTF2Importer ignores normals whose count is not the positions' (with a warning).
    if (n.count != pos.count) prim.normals.reset();
  }
  if (prim.indices) {
    const AccessorView& i = *prim.indices;
    if (i.components != 1) where.Fail("has indices of type " + TypeName(i.components) + ", not SCALAR");
    if (i.componentType != kUnsignedByte && i.componentType != kUnsignedShort && i.componentType != kUnsignedInt) {
      where.Fail("has indices that are not of an unsigned integer type");
    }
  }
  if (prim.mode != kTriangles && prim.Corners() < 3) {
    where.Fail("is a triangle " + std::string(prim.mode == kTriangleStrip ? "strip" : "fan") + " of " +
               Str(prim.Corners()) + " vertices");
  }
  return prim;
}

// KHR_draco_mesh_compression: the primitive's accessors give the layout (count, type),
// the decoded draco mesh the data; attributes not in the extension are stored as usual.
void GltfFile::ReadDracoPrimitive(element json, element draco, element attributes, Primitive* prim) {
  const Where where{path_, prim->where + " KHR_draco_mesh_compression"};
  const Where primWhere{path_, prim->where};
  if (prim->mode == kTriangleFan) where.Fail("is on a triangle fan (draco has triangles and strips only)");
  const std::span<const uint8_t> bytes = BufferView(RequiredUint(where, draco, "bufferView"), where);
  const std::optional<element> dracoAttributes = Member(draco, "attributes");
  if (!dracoAttributes) where.Fail("has no attributes");
  const std::optional<uint64_t> indexAccessor = OptionalUint(primWhere, json, "indices");
  if (!indexAccessor) where.Fail("is on a primitive without indices (draco's faces need them)");
  const AccessorView indexLayout = AccessorLayout(*indexAccessor, primWhere);
  const uint64_t positionAccessor = RequiredUint(primWhere, attributes, "POSITION");
  const std::optional<uint64_t> normalAccessor = OptionalUint(primWhere, attributes, "NORMAL");
  auto id = [&](std::string_view name) {
    const std::optional<uint64_t> v = OptionalUint(where, *dracoAttributes, name);
    return v ? std::optional<uint32_t>(static_cast<uint32_t>(std::min<uint64_t>(*v, UINT32_MAX))) : std::nullopt;
  };
  const std::optional<uint32_t> positionId = id("POSITION"), normalId = id("NORMAL");
  if (!positionId) where.Fail("has no POSITION attribute");
  std::vector<io::DracoAttributeRequest> requests;
  std::vector<uint8_t> positionValues, normalValues;
  prim->positions = AccessorLayout(positionAccessor, primWhere);
  requests.push_back({*positionId, prim->positions.componentType, prim->positions.components, &positionValues});
  if (normalAccessor && normalId) {
    prim->normals = AccessorLayout(*normalAccessor, primWhere);
    requests.push_back({*normalId, prim->normals->componentType, prim->normals->components, &normalValues});
  } else if (normalAccessor) {
    prim->normals = Accessor(*normalAccessor, primWhere);
  }
  io::DracoMesh decoded;
  if (const std::string problem = io::DecodeDracoMesh(bytes, requests, &decoded); !problem.empty()) {
    where.Fail("cannot be read: " + problem);
  }
  if (decoded.points != prim->positions.count) {
    where.Fail("decodes " + Str(decoded.points) + " points, its POSITION accessor has " + Str(prim->positions.count));
  }
  if (decoded.corners.size() != indexLayout.count) {
    where.Fail("decodes " + Str(decoded.corners.size()) + " corners, its indices accessor has " +
               Str(indexLayout.count));
  }
  // assimp's draco support narrows the corners to the indices accessor's type; one that
  // does not fit it has no right value there.
  const uint64_t indexLimit = indexLayout.componentType == kUnsignedByte    ? 0xff
                              : indexLayout.componentType == kUnsignedShort ? 0xffff
                                                                            : 0xffffffff;
  for (const uint32_t corner : decoded.corners) {
    if (corner > indexLimit) where.Fail("decodes point " + Str(corner) + ", beyond its indices accessor's type");
  }
  auto pack = [&](AccessorView* view, std::vector<uint8_t> values) {
    view->stride = uint64_t{ComponentSize(view->componentType)} * view->components;
    view->data = Keep(std::move(values));
  };
  pack(&prim->positions, std::move(positionValues));
  if (normalAccessor && normalId) pack(&*prim->normals, std::move(normalValues));
  AccessorView indices = indexLayout;
  indices.componentType = kUnsignedInt;
  indices.stride = 4;
  std::vector<uint8_t> corners(decoded.corners.size() * 4);
  if (!corners.empty()) std::memcpy(corners.data(), decoded.corners.data(), corners.size());
  indices.data = Keep(std::move(corners));
  prim->indices = indices;
}

// An element of a VEC3 accessor as floats: float as it is; the integer types of
// KHR_mesh_quantization as their value, or normalized as glTF prescribes
// (max(c / 127, -1) for bytes, c / 255 for unsigned bytes, likewise for shorts).
template <class T>
aiVector3D IntegerVec3(const uint8_t* p, bool normalized) {
  T c[3];
  std::memcpy(c, p, sizeof c);
  aiVector3D v;
  float* out[3] = {&v.x, &v.y, &v.z};
  for (int k = 0; k < 3; ++k) {
    const float value = static_cast<float>(c[k]);
    if (!normalized) {
      *out[k] = value;
    } else if constexpr (std::is_signed_v<T>) {
      *out[k] = std::max(value / static_cast<float>(std::numeric_limits<T>::max()), -1.0f);
    } else {
      *out[k] = value / static_cast<float>(std::numeric_limits<T>::max());
    }
  }
  return v;
}

// visit(i, aiVector3D) for the elements i in [lo, hi), with the component type's read
// hoisted out of the loop.
template <class Visit>
void ForEachVec3(const AccessorView& view, uint64_t lo, uint64_t hi, Visit&& visit) {
  auto run = [&](auto read) {
    const uint8_t* p = view.data + lo * view.stride;
    for (uint64_t i = lo; i < hi; ++i, p += view.stride) visit(i, read(p));
  };
  switch (view.componentType) {
    case kFloat:
      return run([](const uint8_t* p) {
        float f[3];
        std::memcpy(f, p, sizeof f);
        return aiVector3D(f[0], f[1], f[2]);
      });
    case kByte:
      return run([&](const uint8_t* p) { return IntegerVec3<int8_t>(p, view.normalized); });
    case kUnsignedByte:
      return run([&](const uint8_t* p) { return IntegerVec3<uint8_t>(p, view.normalized); });
    case kShort:
      return run([&](const uint8_t* p) { return IntegerVec3<int16_t>(p, view.normalized); });
    case kUnsignedShort:
      return run([&](const uint8_t* p) { return IntegerVec3<uint16_t>(p, view.normalized); });
    default:
      return;
  }
}

template <class Visit>
void ForEachVec3(const AccessorView& view, Visit&& visit) {
  ForEachVec3(view, 0, view.count, std::forward<Visit>(visit));
}

// visit(a, b, c) for the primitive's triangles in glTF2Importer's order and winding
// (strips alternate, fans turn about their first vertex), skipping a triangle with a
// vertex out of range as glTF2Importer does.
template <class Visit>
void ForEachTriangle(const Primitive& prim, Visit&& visit) {
  const uint64_t vertices = prim.positions.count;
  const uint64_t n = prim.Corners();
  auto run = [&](auto index) {
    auto emit = [&](uint64_t a, uint64_t b, uint64_t c) {
      if (a < vertices && b < vertices && c < vertices) visit(a, b, c);
    };
    if (prim.mode == kTriangles) {
      for (uint64_t i = 0; i + 3 <= n; i += 3) emit(index(i), index(i + 1), index(i + 2));
    } else if (prim.mode == kTriangleStrip) {
      for (uint64_t i = 0; i + 2 < n; ++i) {
        if ((i + 1) % 2 == 0) {
          emit(index(i + 1), index(i), index(i + 2));
        } else {
          emit(index(i), index(i + 1), index(i + 2));
        }
      }
    } else {
      for (uint64_t i = 0; i + 2 < n; ++i) emit(index(0), index(i + 1), index(i + 2));
    }
  };
  if (!prim.indices) return run([](uint64_t i) { return i; });
  const uint8_t* data = prim.indices->data;
  const size_t stride = prim.indices->stride;
  switch (prim.indices->componentType) {
    case kUnsignedByte:
      return run([&](uint64_t i) { return uint64_t{data[i * stride]}; });
    case kUnsignedShort:
      return run([&](uint64_t i) {
        uint16_t v;
        std::memcpy(&v, data + i * stride, 2);
        return uint64_t{v};
      });
    default:
      return run([&](uint64_t i) {
        uint32_t v;
        std::memcpy(&v, data + i * stride, 4);
        return uint64_t{v};
      });
  }
}

uint64_t CountTriangles(const Primitive& prim) {
  uint64_t count = 0;
  ForEachTriangle(prim, [&](uint64_t, uint64_t, uint64_t) { ++count; });
  return count;
}

// MergeInstances' UsableNormals: every normal finite and not (nearly) zero.
bool UsableNormals(const AccessorView& normals) {
  bool usable = true;
  ForEachVec3(normals,
              [&](uint64_t, const aiVector3D& n) { usable = usable && Finite(n) && n.SquareLength() > 1e-24f; });
  return usable;
}

// The first vertex with a non-finite coordinate, as CheckRawScene reports it.
void CheckFinitePositions(const std::string& path, const Primitive& prim) {
  ForEachVec3(prim.positions, [&](uint64_t, const aiVector3D& p) {
    if (!Finite(p)) Fail(path, "vertex with non-finite coordinates " + Format3(p));
  });
}

// One instanced primitive and where MergeInstances puts it.
struct Part {
  Primitive* prim;
  const aiMatrix4x4* transform;
  bool keepNormals = false;
  uint32_t base = 0;      // its first vertex in its group
  uint16_t material = 0;  // its slot in the mesh's materials (io::MaterialSlots)
};

// The parts of one of MergeInstances' two meshes, their vertices transformed and
// concatenated: those that keep their file normals, or those whose normals are computed.
struct Group {
  std::vector<Part*> parts;
  std::vector<Vec3> positions, normals;
  uint64_t corners = 0;  // before triangles are dropped
};

[[noreturn]] void FailForNoTriangles(const std::string& path, const Primitive& prim) {
  if (prim.NominalTriangles() == 0) {
    Fail(path, prim.where + " has no triangles (" + Str(prim.Corners()) + (prim.indices ? " indices)" : " vertices)"));
  }
  Fail(path, prim.where + " has no triangles (every one has a vertex index out of range)");
}

// For every vertex, the first vertex (the lowest index) with the same key: the classes of
// an exact weld, whatever the threads. Each key is hashed once (in parallel), the
// vertices are sorted into buckets by their hash's top bits (in vertex order within a
// bucket), and each bucket is welded on its own with a table small enough to stay in
// cache; a key compare is needed only where two full hashes are equal. (WeldCorners is
// made for a stream of corners that repeat their vertices, and its cache of recent keys
// does nothing for a file's vertices, which are nearly all distinct.)
template <size_t W, class KeyOf>
std::vector<uint32_t> FirstVertexWithKey(size_t n, const KeyOf& keyOf) {
  // Scratch, first written by the loops below (not filled with zeros first, serially).
  const std::unique_ptr<uint64_t[]> hash(new uint64_t[std::max<size_t>(n, 1)]);
  AdviseHugePages(hash.get(), n * sizeof(uint64_t));
  parallel::ForRanges(0, n, size_t{1} << 15, [&](size_t lo, size_t hi) {
    for (size_t v = lo; v < hi; ++v) hash[v] = HashWeldKey<W>(keyOf(v));
  });
  int bucketBits = 0;
  while (bucketBits < 16 && (size_t{1} << bucketBits) * 1024 < n) ++bucketBits;
  const size_t buckets = size_t{1} << bucketBits;
  auto bucketOf = [&](size_t v) { return bucketBits == 0 ? 0 : static_cast<size_t>(hash[v] >> (64 - bucketBits)); };
  std::vector<uint32_t> start(buckets + 1, 0);
  for (size_t v = 0; v < n; ++v) ++start[bucketOf(v) + 1];
  for (size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  const std::unique_ptr<uint32_t[]> order(new uint32_t[std::max<size_t>(n, 1)]);
  AdviseHugePages(order.get(), n * sizeof(uint32_t));
  {
    std::vector<uint32_t> at(start.begin(), start.end() - 1);
    for (size_t v = 0; v < n; ++v) order[at[bucketOf(v)]++] = static_cast<uint32_t>(v);
  }
  std::vector<uint32_t> first;
  ResizeFresh(first, n);
  parallel::ForRanges(0, buckets, 1, [&](size_t lo, size_t hi) {
    std::vector<uint32_t> table;  // vertex + 1, 0 for a free slot
    for (size_t b = lo; b < hi; ++b) {
      const size_t count = start[b + 1] - start[b];
      size_t size = 16;
      while (size < 2 * count) size *= 2;
      table.assign(size, 0);
      for (size_t k = start[b]; k < start[b + 1]; ++k) {
        const uint32_t v = order[k];
        size_t slot = static_cast<size_t>(hash[v]) & (size - 1);
        first[v] = v;
        for (; table[slot] != 0; slot = (slot + 1) & (size - 1)) {
          const uint32_t u = table[slot] - 1;
          if (hash[u] == hash[v] && SameKey<W>(keyOf(u), keyOf(v))) {
            first[v] = u;
            break;
          }
        }
        if (first[v] == v) table[slot] = v + 1;
      }
    }
  });
  return first;
}

// What JoinIdenticalVertices (withNormals) and ComputeSmoothNormals' weld (computed) do
// to a group's corners: one vertex per distinct key, numbered in order of first use by
// the corners (each part's triangles in order, mirrored parts' corners swapped as in
// MergeInstances), with its first corner's position and normal. Done on the vertices
// first: an indexed mesh has about six corners per vertex, so each key is hashed once,
// not six times, and the corners then only look up their vertex's key class. The same
// numbering and the same first corners, so the same mesh.
template <size_t W, class KeyOf>
Mesh WeldGroup(const std::string& path, Group& group, const KeyOf& keyOf) {
  const size_t vertexCount = group.positions.size();
  const std::vector<uint32_t> keyClass = FirstVertexWithKey<W>(vertexCount, keyOf);
  constexpr uint32_t kUnnumbered = UINT32_MAX;
  std::vector<uint32_t> numberOf, firstVertex;
  ResizeFresh(numberOf, vertexCount, kUnnumbered);
  ReserveFresh(firstVertex, vertexCount);
  Mesh mesh;
  ReserveFresh(mesh.indices, group.corners);
  for (const Part* part : group.parts) {
    const size_t before = mesh.indices.size();
    const bool flip = aiMatrix3x3(*part->transform).Determinant() < 0.0f;
    const uint32_t base = part->base;
    auto number = [&](uint64_t v) {
      const uint32_t vertex = base + static_cast<uint32_t>(v);
      uint32_t& n = numberOf[keyClass[vertex]];
      if (n == kUnnumbered) {
        n = static_cast<uint32_t>(firstVertex.size());
        firstVertex.push_back(vertex);
      }
      mesh.indices.push_back(n);
    };
    ForEachTriangle(*part->prim, [&](uint64_t a, uint64_t b, uint64_t c) {
      number(a);
      number(flip ? c : b);
      number(flip ? b : c);
    });
    if (mesh.indices.size() == before) FailForNoTriangles(path, *part->prim);
    mesh.triangle_materials.insert(mesh.triangle_materials.end(), (mesh.indices.size() - before) / 3, part->material);
  }
  // Most files list their vertices once each and in the order the triangles first use
  // them; then the group's arrays are the mesh's as they are.
  bool asTheyAre = firstVertex.size() == vertexCount;
  for (size_t v = 0; asTheyAre && v < firstVertex.size(); ++v) asTheyAre = firstVertex[v] == v;
  if (asTheyAre) {
    mesh.positions = std::move(group.positions);
    mesh.normals = std::move(group.normals);
    return mesh;
  }
  ResizeFresh(mesh.positions, firstVertex.size());
  if (!group.normals.empty()) ResizeFresh(mesh.normals, firstVertex.size());
  parallel::ForRanges(0, firstVertex.size(), size_t{1} << 15, [&](size_t lo, size_t hi) {
    for (size_t v = lo; v < hi; ++v) mesh.positions[v] = group.positions[firstVertex[v]];
    if (mesh.normals.empty()) return;
    for (size_t v = lo; v < hi; ++v) mesh.normals[v] = group.normals[firstVertex[v]];
  });
  return mesh;
}

Mesh BuildMesh(GltfFile& file, const LoadOptions& options) {
  const std::string& path = file.path();
  const std::vector<Instance> instances = file.CollectInstances();
  // The primitives are read (and their accessors checked) once per mesh; the counts
  // come first, before anything is allocated for the mesh.
  // Every primitive of every instance, in the assimp path's order.
  auto forEachPart = [&](const auto& visit) {
    for (const Instance& inst : instances) {
      for (Primitive& prim : file.MeshPrimitives(inst.mesh)) visit(prim, inst.transform);
    }
  };
  // assimp's glTF importer refuses a primitive whose every triangle is dropped before
  // anything else is checked; so when another check fails first here, this comes first.
  auto failOnAPrimitiveWithoutTriangles = [&] {
    forEachPart([&](const Primitive& prim, const aiMatrix4x4&) {
      if (CountTriangles(prim) == 0) FailForNoTriangles(path, prim);
    });
  };
  // Counted before anything is stored for them (a few nodes can instance a mesh of many
  // primitives many times).
  uint64_t triangles = 0, vertices = 0, partCount = 0;
  bool emptyPart = false;
  forEachPart([&](const Primitive& prim, const aiMatrix4x4&) {
    triangles += prim.NominalTriangles();
    vertices += prim.positions.count;
    emptyPart = emptyPart || prim.NominalTriangles() == 0;
    ++partCount;
  });
  if (emptyPart) failOnAPrimitiveWithoutTriangles();
  if (triangles == 0) {
    Fail(path, file.SkippedPointsOrLines()
                   ? "contains no triangles, only points or lines (which are not drawn)"
                   : "contains no triangles");
  }
  // Every part has a triangle (or is refused) by the time the parts are stored, so more
  // parts than the budget allows triangles is over the budget too.
  if (triangles > options.max_triangles || partCount > options.max_triangles) {
    // The nominal count can include triangles that are dropped (an index out of range);
    // count exactly, and report what the assimp path reports first.
    failOnAPrimitiveWithoutTriangles();
    triangles = 0;
    forEachPart([&](const Primitive& prim, const aiMatrix4x4&) {
      CheckFinitePositions(path, prim);
      triangles += CountTriangles(prim);
    });
    io::CheckTriangleBudget(path, triangles, options);
  }
  // Every position of every instance is transformed (as MergeInstances does), so the
  // vertices are held to the budget too: no triangle uses more than three.
  if (vertices > VertexLimit(options, partCount)) {
    Fail(path, "model has " + Str(vertices) + " vertices, more than the limit of " + Str(options.max_triangles) +
                   " triangles could use");
  }
  std::vector<Part> parts;
  parts.reserve(partCount);
  io::MaterialSlots slots(file.MaterialCount(), [&file](uint64_t m) { return file.ReadMaterial(m); });
  forEachPart([&](Primitive& prim, const aiMatrix4x4& transform) {
    parts.push_back({&prim, &transform, false, 0, slots.Slot(prim.material)});
  });

  // MergeInstances' choice for each part, so that each group is allocated once.
  Group withNormals, computed;
  uint64_t withNormalsVertices = 0, computedVertices = 0;
  for (Part& part : parts) {
    Primitive& prim = *part.prim;
    const float det = aiMatrix3x3(*part.transform).Determinant();
    const bool invertible = std::isfinite(det) && det != 0.0f;
    if (invertible && prim.normals && !prim.usableNormals) prim.usableNormals = UsableNormals(*prim.normals);
    part.keepNormals = invertible && prim.normals && *prim.usableNormals;
    Group& group = part.keepNormals ? withNormals : computed;
    uint64_t& groupVertices = part.keepNormals ? withNormalsVertices : computedVertices;
    if (groupVertices + prim.positions.count > UINT32_MAX) Fail(path, "too many vertices for 32-bit indices");
    part.base = static_cast<uint32_t>(groupVertices);
    groupVertices += prim.positions.count;
    group.corners += 3 * prim.NominalTriangles();
    group.parts.push_back(&part);
  }
  // Each part's vertices in parallel pieces, each to its place in its group; a problem
  // is looked for again, in order, only when one was seen.
  ResizeFresh(withNormals.positions, withNormalsVertices);
  ResizeFresh(withNormals.normals, withNormalsVertices);
  ResizeFresh(computed.positions, computedVertices);
  constexpr size_t kPiece = size_t{1} << 15;
  for (const Part& part : parts) {
    const Primitive& prim = *part.prim;
    const aiMatrix4x4& transform = *part.transform;
    Group& group = part.keepNormals ? withNormals : computed;
    Vec3* positions = group.positions.data() + part.base;
    std::atomic<bool> nonFinite = false;
    parallel::ForRanges(0, prim.positions.count, kPiece, [&](size_t lo, size_t hi) {
      bool finite = true;
      ForEachVec3(prim.positions, lo, hi, [&](uint64_t i, const aiVector3D& raw) {
        finite = finite && Finite(raw);
        const aiVector3D p = transform * raw;
        positions[i] = Vec3(p.x, p.y, p.z);
      });
      if (!finite) nonFinite = true;
    });
    if (nonFinite) {
      failOnAPrimitiveWithoutTriangles();
      CheckFinitePositions(path, prim);
    }
    if (part.keepNormals) {
      aiMatrix3x3 normalMatrix(transform);
      normalMatrix.Inverse().Transpose();
      Vec3* normals = group.normals.data() + part.base;
      parallel::ForRanges(0, prim.normals->count, kPiece, [&](size_t lo, size_t hi) {
        ForEachVec3(*prim.normals, lo, hi, [&](uint64_t i, const aiVector3D& raw) {
          aiVector3D n = normalMatrix * raw;
          const float len = n.Length();
          n = len > 0.0f ? n / len : aiVector3D(0, 1, 0);
          normals[i] = Vec3(n.x, n.y, n.z);
        });
      });
    }
  }
  // MergeInstances: transformed positions can overflow (a huge scale); caught before
  // smoothing, as there.
  for (const Vec3& p : computed.positions) {
    if (!Finite(aiVector3D(p.x, p.y, p.z))) {
      failOnAPrimitiveWithoutTriangles();
      Fail(path,
           "vertex with non-finite coordinates " + Format3(aiVector3D(p.x, p.y, p.z)) + " after its node transform");
    }
  }
  Mesh smooth;
  if (!computed.parts.empty()) {
    const Vec3* positions = computed.positions.data();
    smooth = WeldGroup<3>(path, computed, [&](size_t v) {
      return WeldKey<3>{FoldedBits(positions[v].x), FoldedBits(positions[v].y), FoldedBits(positions[v].z)};
    });
    computed = {};
    SmoothNormalsOfWelded(smooth, options.crease_angle_deg);
  }
  if (withNormals.parts.empty()) {
    slots.Finish(smooth);
    return smooth;
  }
  const Vec3* positions = withNormals.positions.data();
  const Vec3* normals = withNormals.normals.data();
  Mesh mesh = WeldGroup<6>(path, withNormals, [&](size_t v) {
    const Vec3 p = positions[v], n = normals[v];
    return WeldKey<6>{FoldedBits(p.x), FoldedBits(p.y), FoldedBits(p.z),
                      FoldedBits(n.x), FoldedBits(n.y), FoldedBits(n.z)};
  });
  withNormals = {};
  if (smooth.indices.empty()) {
    slots.Finish(mesh);
    return mesh;
  }
  // MergeInstances' Append: the computed part after the one with file normals.
  const auto offset = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), smooth.positions.begin(), smooth.positions.end());
  mesh.normals.insert(mesh.normals.end(), smooth.normals.begin(), smooth.normals.end());
  mesh.indices.reserve(mesh.indices.size() + smooth.indices.size());
  for (const uint32_t i : smooth.indices) mesh.indices.push_back(offset + i);
  mesh.triangle_materials.insert(mesh.triangle_materials.end(), smooth.triangle_materials.begin(),
                                 smooth.triangle_materials.end());
  slots.Finish(mesh);
  return mesh;
}

}  // namespace

std::optional<Mesh> LoadGltf(const std::string& path, const LoadOptions& options) {
  GltfFile file(path, options);
  if (!file.Open()) return std::nullopt;
  return BuildMesh(file, options);
}

}  // namespace fastshade::detail
