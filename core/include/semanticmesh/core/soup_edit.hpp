#pragma once
// Cutting soups apart and putting them together: the tile splitter hands each building
// its faces, and assembles a building from the pieces several tiles gave it.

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

// Area of triangle f, in the soup's units squared.
double triangle_area(const MeshSoup& soup, size_t f);

}  // namespace semanticmesh
