#pragma once
// What fusion is asked (FuseOptions) and what each placement ends with (ComponentResult),
// without the mesh: the district job, the command line and the reports use these, and
// none of them needs CGAL to be compiled (fuser.hpp, which does, includes this).

#include <cstddef>
#include <functional>
#include <string>

#include "semanticmesh/fusion/outcome.hpp"

namespace semanticmesh::fusion {

struct FuseOptions {
  enum class Frames { Auto, Surface, Component };
  Frames frames = Frames::Auto;  // deformation frames; Auto chooses from the rim's noise
  double radius_factor = 1.5;    // patch radius = factor x the rim's half-diagonal
  // Auto: rim noise above which the component's own frame is used, as a share of the
  // component's smaller side (0.0035: 4.2 mm on the 1.2 m library window).
  double rim_noise_share = 0.0035;
  // The scales the surface is seen at, as shares of the component's smaller side: its
  // normals smoothed over a disc of this radius. Frames (parameterization, deformation):
  // a sixth. The sharp-edge test where the rim meets the surface: a third, so a crease
  // of the wall (a roof edge, a corner) shows and one noisy triangle, or a window's own
  // sill and reveal a few centimetres deep, do not.
  double frame_smoothing_share = 1.0 / 6;
  double crease_smoothing_share = 1.0 / 3;
  // A flat component's rim is seated on the wall at its scale (a robust quadric through
  // the ring outside the rim): a rim point farther from it than this share of the
  // component's smaller side (down a reveal, on a spike, on the noise) is brought to that
  // distance; nearer, it stays on the surface, which is then kept exactly around it.
  double seat_tolerance_share = 0.001;
  // Metres from the placement centre to the surface (noisy façades bulge up to 0.5).
  double max_seed_distance = 1.0;
  // The wall under the rim (its robust plane, and its normals at the component's scale
  // where the rim meets it) vs the placement's normal.
  double max_normal_angle_deg = 35;
  // A bent component (its rim leaves its plane: a cornice made for the eaves or a
  // corner) is fused on both faces of the edge it spans, without the plane fit, the
  // normal test and the sharp-edge test: instead each point of its posed rim must have
  // the surface within this share of its smaller side.
  double bent_rim_tolerance_share = 0.25;
  // The share of the rim's length that may run where the surface turns more than that
  // (at the crease scale below) before the rim counts as crossing a crease.
  double max_crease_share = 0.2;
  double min_scale = 0.25, max_scale = 4.0;  // placement size / library size
  // Step 7 may give the strip at most this many more faces than it replaces, as a share
  // of the component's faces: with 0.4, gamma stays at or below 1.4 (plus the cut itself).
  double strip_face_budget = 0.4;
  // k(Q) of eq. 8: a fused component is intact when no vertex of it left its place in
  // the posed library shape by more than this share of the component's smaller side
  // (the deformation included: the rim follows the wall's noise and curvature; a window
  // pulled by a quarter of its size is no longer the library's window).
  double intact_share = 0.25;
  // Ablations of the method, for `semanticmesh compare` (the paper's section 4.4). The
  // defaults are the method; the others are what its comparison says the peers do.
  enum class Parameterization {
    GeodesicVectors,  // method step 4 (eqs. 2-5)
    PlanarProjection  // the patch projected on the seed's tangent plane (figure 7h)
  };
  Parameterization parameterization = Parameterization::GeodesicVectors;
  enum class Embedding {
    KeepOriginalEdges,  // method step 5: a CDT of the faces the rim touches, their edges kept
    // The whole patch re-triangulated by constrained Delaunay from its vertices, the rim
    // and its outline only: original interior edges are lost (the commercial tool, Fusion360)
    Retriangulate
  };
  Embedding embedding = Embedding::KeepOriginalEdges;
  // How a fused component is textured (a placement's own `texture` wins). Photo: from the
  // façade's texture under it, where the surface there has one (else as Library).
  // Library: the component's own materials and texture coordinates, or its class's
  // colour where it has none.
  enum class Texture { Photo, Library };
  Texture texture = Texture::Photo;
  // Called as each step of a component's fusion begins ("pose", "locate", "patch",
  // "split rim", "deform", "stitch", "validate"): a debugging aid, and how the tests
  // make a step throw. Whatever it throws is contained like any failure inside the
  // fusion: the component is rolled back and reported failed.
  std::function<void(const char* step)> on_step;
};

// The outcome (status, failure, reason) and what the fusion measured.
struct ComponentResult : Outcome {
  std::string id;
  std::string component;
  std::string group;           // "window_0007" when fused
  std::string frames;          // "surface" or "component"
  std::string texture;         // when fused: "photo" or "library"
  std::string texture_reason;  // when fused: why "library" where "photo" was asked for
  double rim_noise = 0;        // metres: RMS off the best quadratic through the rim
  double patch_radius = 0;
  size_t faces_removed = 0, faces_added = 0, component_faces = 0;
  double quality = 0;  // mean triangle quality of the new patch V_i
  // Metres: the largest distance of a component vertex from its place in the posed
  // library shape, after the deformation; `intact` (k(Q)) when fused and within
  // FuseOptions::intact_share of the smaller side. α = k(Q) x quality.
  double shape_deviation = 0;
  bool intact = false;
  double seconds = 0;
};

}  // namespace semanticmesh::fusion
