#pragma once
// Repair of an input soup into a consistently oriented combinatorial 2-manifold, so that
// build_mesh() accepts it. Every change is counted; nothing is changed silently.

#include <cstddef>
#include <string>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh {

struct RepairOptions {
  bool merge_duplicate_vertices = true;  // bit-identical positions become one vertex
  bool remove_degenerate_faces = true;   // repeated vertex, or zero area (exact predicate)
  bool remove_duplicate_faces = true;    // same three vertices, either orientation
  bool make_manifold = true;             // split non-manifold vertices and edges, orient
};

struct RepairReport {
  size_t merged_vertices = 0;        // positions removed because another was identical
  size_t degenerate_faces = 0;       // faces removed: repeated vertex or collinear corners
  size_t duplicate_faces = 0;        // faces removed: same vertex set as an earlier face
  size_t split_vertices = 0;         // vertex copies added to separate non-manifold fans
  size_t reversed_faces = 0;         // faces flipped to agree with their neighbours
  std::vector<int32_t> face_origin;  // for each output face, the input face it came from
  bool changed() const;
  std::string summary() const;  // "merged 3 vertices, removed 1 degenerate face, ..."
};

// Repairs in place; attributes (texture coordinates, normals, material, group) follow
// their corners and faces. Postcondition with all options on: is_polygon_mesh(soup).
RepairReport repair_soup(MeshSoup& soup, const RepairOptions& options = {});

// True when build_mesh() will accept the soup (CGAL's own test).
bool is_polygon_mesh(const MeshSoup& soup);

}  // namespace semanticmesh
