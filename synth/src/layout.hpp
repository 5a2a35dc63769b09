#pragma once
// The district plan: lots on a grid, one building per lot, with its shape, height, roof,
// façade kind and wall curves (internal to synth). Plans are small; meshes are made
// from them on demand, so memory does not grow with the district.

#include <string>
#include <vector>

#include "semanticmesh/synth/district.hpp"
#include "semanticmesh/synth/facade_kind.hpp"
#include "wall_curve.hpp"

namespace semanticmesh::synth::detail {

enum class Shape { Rectangle, LShape, Courtyard, ArcFront, Cylinder };
enum class Roof { Flat, Gable };

const char* shape_name(Shape s);

inline constexpr double kFloorHeight = 3.0;

struct BuildingPlan {
  int index = 0;
  std::string id;  // "b0001"
  Shape shape = Shape::Rectangle;
  Roof roof = Roof::Flat;
  FacadeKind facade = FacadeKind::Planar;
  int floors = 2;
  double ground_z = 0;        // terrain level at the door (floor 0)
  double base_z = 0;          // bottom of the walls, a little below the terrain
  double eave_z = 0;          // top of the walls
  double ridge_rise = 0;      // gable roofs: ridge height above the eaves
  bool gable_along_x = true;  // gable roofs: ridge direction
  bool balconies = false;
  std::vector<WallRing> rings;  // [0] outer (counter-clockwise), then courtyards (clockwise)
  Point2 lot_centre{0, 0};      // district-local; also the building frame's origin
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // plan bounding box, district-local
  uint8_t colour[3] = {200, 190, 170};

  double height() const { return eave_z + ridge_rise - ground_z; }
};

// District-local coordinates: metres from the tile set's origin (x east, y north).
std::vector<BuildingPlan> plan_district(const SynthOptions& options);
double terrain_height(double x, double y);
// Extent of the district (all lots plus a street margin), district-local.
struct Extent {
  double min_x, min_y, max_x, max_y;
};
Extent district_extent(const SynthOptions& options);

}  // namespace semanticmesh::synth::detail
