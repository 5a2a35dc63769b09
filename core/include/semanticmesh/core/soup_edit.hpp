#pragma once
// Cutting soups apart and putting them together: the tile splitter hands each building
// its faces, and assembles a building from the pieces several tiles gave it.

#include <cstddef>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh {

// The faces f with keep[f], with only the positions, texture coordinates and normals
// they use (renumbered in order of first use). Materials, material libraries, groups and
// the frame are copied whole, so face_material and face_group keep their values.
MeshSoup select_faces(const MeshSoup& soup, const std::vector<char>& keep);

// Appends `from` to `to`: its arrays after `to`'s, indices shifted; materials and groups
// matched by name (a material of `from` whose name `to` has is taken to be the same).
void append_soup(MeshSoup& to, const MeshSoup& from);

// Makes bit-identical positions one (the first keeps its place; the rest follow in order
// of first occurrence); corners keep their texture coordinates and normals. Tile formats
// that store a vertex per position and texture coordinate (OSGB, glTF) duplicate every
// position on a texture seam and at each geometry's border: welded, the mesh is as
// connected as the OBJ it was made from. Returns how many positions went.
size_t merge_identical_positions(MeshSoup& soup);

// Area of triangle f, in the soup's units squared.
double triangle_area(const MeshSoup& soup, size_t f);

}  // namespace semanticmesh
