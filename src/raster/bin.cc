#include "raster/bin.h"

namespace fastshade::raster {

void BinTriangles(const TileGrid& grid, BinnedChunk* chunk) {
  const int numTiles = grid.Count();
  chunk->offsets.assign(size_t(numTiles) + 1, 0);
  int tx0, ty0, tx1, ty1;
  for (const TriangleSetup& t : chunk->tris) {
    TileGrid::TilesOf(t.minX, t.minY, t.maxX, t.maxY, &tx0, &ty0, &tx1, &ty1);
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) ++chunk->offsets[size_t(ty) * grid.tilesX + tx + 1];
  }
  for (int i = 0; i < numTiles; ++i) chunk->offsets[i + 1] += chunk->offsets[i];
  chunk->ids.resize(chunk->offsets[numTiles]);
  std::vector<uint32_t> cursor(chunk->offsets.begin(), chunk->offsets.end() - 1);
  for (uint32_t id = 0; id < chunk->tris.size(); ++id) {
    const TriangleSetup& t = chunk->tris[id];
    TileGrid::TilesOf(t.minX, t.minY, t.maxX, t.maxY, &tx0, &ty0, &tx1, &ty1);
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) chunk->ids[cursor[size_t(ty) * grid.tilesX + tx]++] = id;
  }
}

}  // namespace fastshade::raster
