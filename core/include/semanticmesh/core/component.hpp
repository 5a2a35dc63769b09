#pragma once
// A library component (method.md: Q̂): an open mesh at standard size whose single
// boundary loop is the rim that meets the façade, in the component frame:
//   origin at the rim's centre, x = width (to the right seen from outside),
//   y = up (height), z = outward (depth); the rim lies in the plane z = 0.

#include <string>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/core/semantic.hpp"

namespace semanticmesh {

struct ComponentSpec {
  std::string name;  // library name used by placements ("window")
  SemanticClass semantic = SemanticClass::Unclassified;
  double width = 0, height = 0, depth = 0;  // standard size, metres (depth: extent along z)
  std::string mesh_file;                    // relative to the library folder
};

struct Component {
  ComponentSpec spec;
  MeshSoup mesh;
};

}  // namespace semanticmesh
