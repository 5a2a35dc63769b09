#pragma once
// What `info` reports about a soup's combinatorics, computed on the soup itself so that
// non-manifold input (which a halfedge mesh cannot even hold) can still be described.

#include <cstddef>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh {

struct TopologyReport {
  size_t edges = 0;                  // distinct undirected edges
  size_t border_edges = 0;           // edges with one incident face
  size_t border_loops = 0;           // closed chains of border edges (see topology.cpp)
  size_t non_manifold_edges = 0;     // edges with three or more incident faces
  size_t non_manifold_vertices = 0;  // vertices whose faces form two or more fans
  size_t inconsistent_edges = 0;     // two faces traverse the edge in the same direction
  size_t degenerate_faces = 0;       // a repeated vertex index (zero area is not checked here)
  size_t duplicate_faces = 0;        // same vertex set as an earlier face
  size_t isolated_vertices = 0;      // positions no face uses
  size_t components = 0;             // connected components of faces (sharing a vertex)
};

TopologyReport analyze_topology(const MeshSoup& soup);

// The border loops as vertex sequences, each running against its faces' orientation
// (so a disk's loop runs clockwise seen from the side its faces face). Degenerate faces
// are ignored. Open chains (inconsistent orientation) are returned as they were walked.
std::vector<std::vector<int32_t>> border_loops(const MeshSoup& soup);

}  // namespace semanticmesh
