#pragma once
// Geometric checks on a soup, through CGAL (exact predicates): self-intersections and
// zero-area faces. Slower than the topology report: `info` runs them with --check.

#include <cstddef>
#include <utility>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh {

struct SelfIntersectionReport {
  std::vector<std::pair<int32_t, int32_t>> face_pairs;  // sorted, first < second
  size_t faces_involved = 0;
};

// Pairs of faces that intersect other than along the edge or vertex they share. The soup
// is made manifold on a copy first (repair_soup), which moves no point.
SelfIntersectionReport find_self_intersections(const MeshSoup& soup);

// Faces whose three corners are collinear (exact predicate), repeated indices included.
size_t count_zero_area_faces(const MeshSoup& soup);

}  // namespace semanticmesh
