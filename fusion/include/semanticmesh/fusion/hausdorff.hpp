#pragma once
// The β metric (method.md, eq. 8): the Hausdorff distance between the fused result S' and
// a reference model S̃, for the whole building or one component group at a time.
// Each surface is sampled deterministically - every vertex, every edge midpoint and a
// regular barycentric grid on every face whose steps are at most sample_spacing long - and
// each sample's distance to the other surface is exact up to rounding (closest point in an
// AABB tree), so the result never exceeds the true distance and falls short of it by at
// most sample_spacing/√3 (every point of a face lies that close to a grid point, and a
// distance to a surface moves by no more than the point does; faces longer than 2^20
// spacings get a coarser grid). Cost: O(samples · log faces) queries plus
// O(faces · log faces) to build the trees; the samples are not stored.
// Faces with a non-finite corner are not part of a surface; degenerate (collinear or
// point-like) faces count as the segment or point they are.
// Precondition: check_invariants(soup) is empty. Thread safety: free functions over
// their arguments.

#include <string>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::fusion {

// The faces of every group named `group_name` as a soup of their own: faces in their
// order, positions, texture coordinates and normals renumbered compactly in order of
// first use, materials and material libraries copied as they are, the one group at index
// 0, the frame kept. Empty (no faces, no groups) when no group has that name.
MeshSoup extract_group(const MeshSoup& soup, const std::string& group_name);

struct HausdorffOptions {
  // Metres between surface samples (the longest grid step on a face). Not positive or
  // not finite: vertices and edge midpoints only.
  double sample_spacing = 0.02;
  // Faces whose longest edge is shorter than this are sampled at their vertices only: a
  // dense mesh measured against a simplification of it, whose distance from it is
  // largest at the vertices taken away, costs a query per vertex, its large faces
  // (flat walls) still sampled. 0: every face as above.
  double vertices_only_below = 0;
};

// Symmetric Hausdorff distance between two triangle soups: the larger of the two
// one-sided distances. +inf when either has no (finite) face.
double hausdorff_distance(const MeshSoup& a, const MeshSoup& b, const HausdorffOptions& = {});
// One direction only: the largest distance from a sample of a to the surface of b.
// +inf when either has no (finite) face.
double one_sided_hausdorff(const MeshSoup& a, const MeshSoup& b, const HausdorffOptions& = {});

}  // namespace semanticmesh::fusion
