#include "io/gltf_draco.h"

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/mesh/mesh.h>

#include <cstring>
#include <memory>
#include <new>

#include "io/importers.h"

namespace fastshade::io {

namespace {

// One point's value as the accessor's component type T, `components` of them.
template <class T>
bool CopyValues(const draco::PointAttribute& attribute, uint64_t points, uint32_t components,
                std::vector<uint8_t>* out) {
  out->resize(points * components * sizeof(T));
  T value[4] = {};
  uint8_t* to = out->data();
  for (uint64_t p = 0; p < points; ++p) {
    const draco::AttributeValueIndex index = attribute.mapped_index(draco::PointIndex(static_cast<uint32_t>(p)));
    if (index.value() >= attribute.size()) return false;
    if (!attribute.ConvertValue<T>(index, static_cast<int8_t>(components), value)) return false;
    std::memcpy(to, value, components * sizeof(T));
    to += components * sizeof(T);
  }
  return true;
}

bool CopyAttribute(const draco::PointAttribute& attribute, uint64_t points, const DracoAttributeRequest& request) {
  switch (request.componentType) {
    case 5120:
      return CopyValues<int8_t>(attribute, points, request.components, request.values);
    case 5121:
      return CopyValues<uint8_t>(attribute, points, request.components, request.values);
    case 5122:
      return CopyValues<int16_t>(attribute, points, request.components, request.values);
    case 5123:
      return CopyValues<uint16_t>(attribute, points, request.components, request.values);
    case 5125:
      return CopyValues<uint32_t>(attribute, points, request.components, request.values);
    case 5126:
      return CopyValues<float>(attribute, points, request.components, request.values);
    default:
      return false;
  }
}

}  // namespace

std::string importers::DecodeDracoMesh(std::span<const uint8_t> bytes,
                                       std::span<const DracoAttributeRequest> requests, DracoMesh* mesh) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) return "cannot decode its draco data (" + decoded.status().error_msg_string() + ")";
  const std::unique_ptr<draco::Mesh>& draco = decoded.value();
  if (draco == nullptr) return "cannot decode its draco data";
  mesh->points = draco->num_points();
  mesh->corners.resize(3 * size_t{draco->num_faces()});
  for (uint32_t f = 0; f < draco->num_faces(); ++f) {
    const draco::Mesh::Face& face = draco->face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k) {
      if (face[k].value() >= mesh->points) return "its draco data has a face with a point out of range";
      mesh->corners[3 * size_t{f} + k] = face[k].value();
    }
  }
  for (const DracoAttributeRequest& request : requests) {
    const draco::PointAttribute* attribute = draco->GetAttributeByUniqueId(request.uniqueId);
    if (attribute == nullptr) return "its draco data has no attribute " + std::to_string(request.uniqueId);
    // The mapping from points to values must cover every point before it is read.
    if (!attribute->is_mapping_identity() && attribute->indices_map_size() < mesh->points) {
      return "its draco attribute " + std::to_string(request.uniqueId) + " does not map every point";
    }
    if (attribute->num_components() != request.components) {
      return "its draco attribute " + std::to_string(request.uniqueId) + " has " +
             std::to_string(attribute->num_components()) + " components, the accessor " +
             std::to_string(request.components);
    }
    if (!CopyAttribute(*attribute, mesh->points, request)) {
      return "its draco attribute " + std::to_string(request.uniqueId) + " cannot be read as the accessor's type";
    }
  }
  return {};
}

}  // namespace fastshade::io
