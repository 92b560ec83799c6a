// Tile binning: each triangle goes to the list of every tile its bounding box touches,
// in two passes (count, then fill) into one compressed array per chunk.
#include "render/frame.h"

namespace fastshade::render {

void BinTriangles(const TileGrid& grid, BinnedChunk* chunk) {
  const int numTiles = grid.Count();
  chunk->offsets.assign(size_t(numTiles) + 1, 0);
  for (const raster::TriangleSetup& t : chunk->tris) {
    const int tx0 = t.minX / kTileSize, tx1 = (t.maxX - 1) / kTileSize;
    const int ty0 = t.minY / kTileSize, ty1 = (t.maxY - 1) / kTileSize;
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) ++chunk->offsets[size_t(ty) * grid.tilesX + tx + 1];
  }
  for (int i = 0; i < numTiles; ++i) chunk->offsets[i + 1] += chunk->offsets[i];
  chunk->ids.resize(chunk->offsets[numTiles]);
  std::vector<uint32_t> cursor(chunk->offsets.begin(), chunk->offsets.end() - 1);
  for (uint32_t id = 0; id < chunk->tris.size(); ++id) {
    const raster::TriangleSetup& t = chunk->tris[id];
    const int tx0 = t.minX / kTileSize, tx1 = (t.maxX - 1) / kTileSize;
    const int ty0 = t.minY / kTileSize, ty1 = (t.maxY - 1) / kTileSize;
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) chunk->ids[cursor[size_t(ty) * grid.tilesX + tx]++] = id;
  }
}

}  // namespace fastshade::render
