#pragma once
// The six-building reference district (run_outputs.hpp) delivered as other software
// delivers tile sets, made once per ctest run (testing::shared_output): as OSGB by
// osgconv (tests/support/make_osgb_tileset.sh: ContextCapture's PagedLOD tree) and as
// 3D Tiles by gltfpack, gltf-pipeline and 3d-tiles-tools from the tiles re-expressed in
// ENU (tests/support/make_3dtiles_tileset.sh: a tile set per variant).

#include <filesystem>

#include "run_outputs.hpp"
#include "test_support.hpp"

namespace semanticmesh::testing {

inline const SharedRun& reference() {
  return six_buildings();
}

// <returned>/tiles: metadata.xml and Data/Tile_*/Tile_*.osgb with their levels.
inline const std::filesystem::path& osgb_tiles() {
  return shared_output("buildings_6_osgb", [](const std::filesystem::path& to) {
    const CommandResult r =
        run_shell(shell_quote(SEMANTICMESH_SOURCE_DIR "/tests/support/make_osgb_tileset.sh") + " " +
                  shell_quote((reference().district / "tiles").string()) + " " +
                  shell_quote((to / "tiles").string()));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0;
  });
}

// <returned>/<variant>/tileset.json: plain, meshopt, quantized, draco, b3dm, ...
inline const std::filesystem::path& tiles3d_sets() {
  return shared_output("buildings_6_3dtiles", [](const std::filesystem::path& to) {
    const CommandResult r =
        run_shell(shell_quote(SEMANTICMESH_SOURCE_DIR "/tests/support/make_3dtiles_tileset.sh") +
                  " " + shell_quote((reference().district / "tiles").string()) + " " +
                  shell_quote(to.string()) + " " + shell_quote(SEMANTICMESH_TILES3D_FIXTURE) + " " +
                  shell_quote(SEMANTICMESH_SOURCE_DIR "/tools/node_modules/.bin"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0;
  });
}

}  // namespace semanticmesh::testing
