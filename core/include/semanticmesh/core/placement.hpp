#pragma once
// A component placement: where a detector (or the synthetic district) says a window,
// door or balcony sits on a façade. The project's placement format (GeoJSON) is
// described in the README; io/placements.hpp reads and writes it.

#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/core/vec.hpp"

namespace semanticmesh {

struct Placement {
  std::string id;               // unique within its file
  std::string building;         // footprint id; empty: found by location
  std::string component;        // library name ("window", "door", "balcony", ...)
  Vec3 centre{0, 0, 0};         // component centre, in the collection's CRS
  Vec3 normal{0, 0, 1};         // outward façade normal (unit)
  Vec3 up{0, 0, 1};             // the component's up direction (unit, orthogonal to normal)
  double width = 0;             // metres, along up × normal (to the right seen from outside)
  double height = 0;            // metres, along up
  std::optional<double> depth;  // metres, along normal (library default when absent)
  // How the fused component is textured: "photo" (from the façade's own texture under it),
  // "library" (the component's material), or empty: the run's choice.
  std::string texture;
  // Synthetic data only: what a correct pipeline must do with it, and why.
  std::string expect;  // "fuse", "reject" or empty
  std::string reason;

  bool operator==(const Placement&) const = default;
};

// A feature of a placement file that could not be used, kept so that a report can
// account for every feature of the file.
struct UnreadPlacement {
  size_t feature = 0;               // its index among the file's features
  std::string id;                   // as written, when it is a non-empty string
  std::string building, component;  // as written, where they are strings
  std::string reason;               // why it was left out
};

struct PlacementSet {
  std::optional<Crs> crs;  // the CRS the centres are in
  std::vector<Placement> placements;
  std::vector<UnreadPlacement> unread;  // features left out, in file order
};

}  // namespace semanticmesh
