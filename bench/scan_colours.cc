// Which model files carry colours or textures, as assimp reads them: for each path given,
// one line "PATH vertex_colors=0|1 textures=N colored_materials=N", where a coloured
// material is one whose diffuse colour is not grey. bench/contact_sheet.py renders the
// files with one of them set next to f3d. Files assimp cannot read print nothing.
#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <cstdio>

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(argv[i], 0);
    if (scene == nullptr) continue;
    bool colors = false;
    unsigned textures = 0, colored = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) colors = colors || scene->mMeshes[m]->HasVertexColors(0);
    for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
      const aiMaterial* material = scene->mMaterials[m];
      textures += material->GetTextureCount(aiTextureType_DIFFUSE) + material->GetTextureCount(aiTextureType_BASE_COLOR);
      aiColor4D c;
      if (material->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS && !(c.r == c.g && c.g == c.b)) ++colored;
    }
    std::printf("%s vertex_colors=%d textures=%u colored_materials=%u\n", argv[i], colors ? 1 : 0, textures, colored);
  }
  return 0;
}
