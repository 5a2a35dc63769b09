// Fusion on every building of a synthetic district with all four façade kinds: the
// issue's bar, measured against the district's exact truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>

#include "failure_printer.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/fusion/quality.hpp"
#include "semanticmesh/io/component_library.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/mesh/geometry_checks.hpp"
#include "semanticmesh/mesh/repair.hpp"
#include "semanticmesh/synth/district.hpp"
#include "test_support.hpp"

namespace semanticmesh::fusion {
namespace {

namespace fs = std::filesystem;

// A synthetic district in dir/d and what the fusion reads of it.
struct District {
  Result<PlacementSet> placements;
  Result<std::vector<Component>> library;
  Result<FootprintSet> footprints;
  bool ok() const { return placements.ok() && library.ok() && footprints.ok(); }
};

District write_and_read(const fs::path& dir, const synth::SynthOptions& o) {
  EXPECT_TRUE(synth::write_district(dir / "d", o).ok());
  return {io::read_placements(dir / "d/placements.geojson"),
          io::read_component_library(dir / "d/components"),
          io::read_footprints(dir / "d/footprints.gpkg")};
}

// One building of the district, read (and repaired first, as the pipeline reads it, when
// build_mesh would refuse it: holes may leave a pinched vertex) and fused.
struct FusedBuilding {
  size_t faces_before = 0, loops_before = 0, intersections_before = 0;
  std::vector<Placement> placements;  // the building's, in its frame
  BuildingFuseResult result;
  MeshSoup out;
};

std::optional<FusedBuilding> fuse_one(const fs::path& dir, const District& d,
                                      const std::string& id) {
  Result<MeshSoup> soup = io::read_obj(dir / "d/buildings" / (id + ".obj"));
  if (!soup.ok() || !soup->frame) return std::nullopt;
  if (!is_polygon_mesh(*soup)) repair_soup(*soup);
  FusedBuilding b;
  b.faces_before = soup->face_count();
  b.loops_before = analyze_topology(*soup).border_loops;
  b.intersections_before = find_self_intersections(*soup).face_pairs.size();
  Result<Mesh> mesh = build_mesh(*soup);
  if (!mesh.ok()) return std::nullopt;
  b.placements = testing::placements_of(d.placements->placements, id, soup->frame->origin);
  BuildingFuseOptions options;
  options.building = id;
  b.result = fuse_building(*mesh, b.placements, *d.library, options);
  b.out = to_soup(*mesh);
  return b;
}

TEST(FuseDistrict, FusesValidPlacementsAndRejectsBadOnesOnEveryFacadeKind) {
  testing::TempDir dir;
  synth::SynthOptions o;
  o.buildings = 12;
  o.seed = 7;
  o.bad_placements = 0.1;
  District d = write_and_read(dir.path(), o);
  ASSERT_TRUE(d.ok());
  const Result<FootprintSet>& footprints = d.footprints;

  std::map<std::string, std::array<size_t, 2>> by_kind;  // fused, valid
  std::map<std::string, double> worst_beta;              // per façade kind, over components
  std::map<std::string, double> worst_quality;           // per façade kind, over buildings
  size_t bad = 0, bad_rejected = 0;
  for (const Footprint& f : footprints->footprints) {
    const std::optional<FusedBuilding> b = fuse_one(dir.path(), d, f.id);
    ASSERT_TRUE(b) << f.id;
    const auto& [faces_before, loops_before, intersections_before, local, r, out] = *b;
    ASSERT_EQ(r.components.size(), local.size());
    for (size_t i = 0; i < r.components.size(); ++i) {
      const ComponentResult& c = r.components[i];
      const Placement& p = local[r.placement[i]];
      if (p.expect == "fuse") {
        by_kind[f.facade_kind][1]++;
        by_kind[f.facade_kind][0] += c.status == ComponentResult::Status::Fused;
      } else {
        ++bad;
        bad_rejected += c.status != ComponentResult::Status::Fused;
        EXPECT_NE(c.status, ComponentResult::Status::Fused)
            << p.id << " (" << p.reason << ") was fused";
        EXPECT_NE(c.failure, Failure::None) << p.id;
        EXPECT_FALSE(c.reason.empty()) << p.id;
      }
    }
    // β per component: the fused component against the same instance in the exact reference.
    Result<MeshSoup> reference = io::read_obj(dir / "d/reference" / (f.id + ".obj"));
    ASSERT_TRUE(reference.ok());
    for (size_t i = 0; i < r.components.size(); i += 3) {  // every third: the test stays fast
      const ComponentResult& c = r.components[i];
      if (c.status != ComponentResult::Status::Fused || local[r.placement[i]].expect != "fuse")
        continue;
      const double beta = hausdorff_distance(extract_group(out, c.group),
                                             extract_group(*reference, c.group), {0.05});
      double& worst = worst_beta[f.facade_kind];
      worst = std::max(worst, beta);
      // On a noisy façade the rim is seated on the bulging wall around it (a bulge of up to
      // 0.5 m is flattened to 0.3 under a component), the reference on the true wall:
      // worst 0.250 m.
      EXPECT_LT(beta, f.facade_kind == "noisy" ? 0.27 : 0.15)
          << c.id << " on a " << f.facade_kind << " facade";
    }
    // Step 7: the surface around the components (the strips and the faces untouched) keeps
    // a fair shape. Worst building here: planar 0.51, curved 0.60, noisy 0.63; the input
    // meshes are 0.65 to 0.77, and strips cut but not refined fall to 0.37 to 0.47.
    double quality_sum = 0;
    size_t surface_faces = 0;
    for (size_t k = 0; k < out.triangles.size(); ++k) {
      const int32_t g = out.face_group[k];
      if (g != kNone && out.groups[g].instance >= 0) continue;  // a component
      const Tri& tri = out.triangles[k];
      quality_sum +=
          triangle_quality(out.positions[tri[0]], out.positions[tri[1]], out.positions[tri[2]]);
      ++surface_faces;
    }
    const double surface_quality = quality_sum / static_cast<double>(surface_faces);
    double& worst_q = worst_quality.try_emplace(f.facade_kind, 1.0).first->second;
    worst_q = std::min(worst_q, surface_quality);
    EXPECT_GE(surface_quality, 0.45) << f.id << " (" << f.facade_kind << ")";
    const TopologyReport t = analyze_topology(out);
    EXPECT_LE(t.border_loops, loops_before) << f.id;
    EXPECT_LE(find_self_intersections(out).face_pairs.size(), intersections_before) << f.id;
    EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices, 0u) << f.id;
    const double gamma = face_count_ratio(out.face_count(), faces_before, r.library_faces_fused);
    EXPECT_GE(gamma, 0.9) << f.id;
    EXPECT_LE(gamma, 1.5) << f.id;
  }
  ASSERT_EQ(by_kind.size(), 3u);
  size_t fused = 0, valid = 0;
  // Issue 20's bar: 99% of the valid placements on each kind.
  for (const auto& [kind, n] : by_kind) {
    std::printf("%s facades: %zu of %zu valid placements fused\n", kind.c_str(), n[0], n[1]);
    EXPECT_GE(static_cast<double>(n[0]), 0.99 * static_cast<double>(n[1])) << kind;
    fused += n[0];
    valid += n[1];
  }
  EXPECT_GE(static_cast<double>(fused), 0.99 * static_cast<double>(valid));
  for (const auto& [kind, beta] : worst_beta)
    std::printf("worst component beta on %s facades: %.4f m\n", kind.c_str(), beta);
  for (const auto& [kind, q] : worst_quality)
    std::printf("worst surface mean quality on %s facades: %.3f\n", kind.c_str(), q);
  EXPECT_GT(bad, 10u);
  EXPECT_EQ(bad_rejected, bad);
}

// The photogrammetric kind (issue 20, point 9): dense recessed openings with holes,
// spikes and fragments, and placements with a detector's errors. The target is 97%
// of the valid placements intact. Measured:
// 63 of 64 intact (98.4%; the other one fails the validation: the patch cuts the surface
// around it; docs/results.md says more). The floor is the 97%.
constexpr double kPhotogrammetricIntactFloor = 0.97;

TEST(FuseDistrict, PhotogrammetricFacades) {
  testing::TempDir dir;
  synth::SynthOptions o;
  o.buildings = 2;  // seed 3: a rectangle and an L-shape, 2 floors, 64 valid placements
  o.seed = 3;
  o.bad_placements = 0.1;
  o.facade_kinds = {synth::FacadeKind::Photogrammetric};
  District d = write_and_read(dir.path(), o);
  ASSERT_TRUE(d.ok());
  const Result<FootprintSet>& footprints = d.footprints;

  size_t valid = 0, fused = 0, intact = 0, bad = 0, bad_rejected = 0;
  std::map<std::string, size_t> reasons;  // why valid placements are not intact, by kind
  for (const Footprint& f : footprints->footprints) {
    ASSERT_EQ(f.facade_kind, "photogrammetric");
    const std::optional<FusedBuilding> b = fuse_one(dir.path(), d, f.id);
    ASSERT_TRUE(b) << f.id;
    const auto& [faces_before, loops_before, intersections_before, local, r, out] = *b;
    ASSERT_EQ(r.components.size(), local.size());
    for (size_t i = 0; i < r.components.size(); ++i) {
      const ComponentResult& c = r.components[i];
      const Placement& p = local[r.placement[i]];
      if (p.expect != "fuse") {
        ++bad;
        bad_rejected += c.status != ComponentResult::Status::Fused;
        EXPECT_NE(c.failure, Failure::None) << p.id;
        EXPECT_FALSE(c.reason.empty()) << p.id;
        continue;
      }
      ++valid;
      fused += c.status == ComponentResult::Status::Fused;
      intact += c.intact;
      if (!c.intact) {
        ++reasons[c.status == ComponentResult::Status::Fused
                      ? "fused, not intact"
                      : std::string(status_name(c.status)) + ": " + failure_name(c.failure)];
      }
    }
    const size_t loops_after = analyze_topology(out).border_loops;
    const size_t intersections_after = find_self_intersections(out).face_pairs.size();
    std::printf("%s: %zu faces, border loops %zu -> %zu, self-intersecting pairs %zu -> %zu\n",
                f.id.c_str(), faces_before, loops_before, loops_after, intersections_before,
                intersections_after);
    EXPECT_LE(loops_after, loops_before) << f.id;
    EXPECT_LE(intersections_after, intersections_before) << f.id;
  }
  const double rate = static_cast<double>(intact) / static_cast<double>(valid);
  std::printf(
      "photogrammetric: %zu of %zu valid placements intact (%.1f%%; target 97%%), %zu "
      "fused; %zu of %zu bad ones rejected\n",
      intact, valid, 100 * rate, fused, bad_rejected, bad);
  for (const auto& [why, n] : reasons)
    std::printf("  %4zu  %s\n", n, why.c_str());
  EXPECT_EQ(valid, 64u);
  EXPECT_GE(rate, kPhotogrammetricIntactFloor);
  EXPECT_EQ(bad_rejected, bad);
}

}  // namespace
}  // namespace semanticmesh::fusion
