// KHR_draco_mesh_compression for the glTF reader (io/gltf_mesh.cc): the decode of a
// primitive's compressed bufferView with Debian's libdraco (the one assimp links), in a
// file of its own so that draco's headers reach one translation unit only.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace fastshade::io {

// One vertex attribute wanted from the draco mesh: its unique id (the extension's
// "attributes" value) and the accessor's component type and count, so the values come
// out as the accessor describes them (packed, one element per draco point).
struct DracoAttributeRequest {
  uint32_t uniqueId = 0;
  uint32_t componentType = 0;  // a glTF componentType (5120..5126)
  uint32_t components = 0;
  std::vector<uint8_t>* values = nullptr;
};

struct DracoMesh {
  uint64_t points = 0;
  std::vector<uint32_t> corners;  // three point indices per face, in draco's face order
};

// Decodes `bytes` as a draco mesh and fills every request with its attribute's values
// (draco's ConvertValue into the accessor's type: what assimp's draco support does).
// Returns the problem in a few words, or an empty string. The decoder's output is
// checked before it is read (point indices against the point count, attribute value
// indices against the attribute's size).
std::string DecodeDracoMesh(std::span<const uint8_t> bytes, std::span<const DracoAttributeRequest> requests,
                            DracoMesh* mesh);

}  // namespace fastshade::io
