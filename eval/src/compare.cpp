#include "semanticmesh/eval/compare.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <unordered_map>

#include "semanticmesh/baselines/boolean.hpp"
#include "semanticmesh/baselines/voxel.hpp"
#include "semanticmesh/core/geometry.hpp"
#include "semanticmesh/core/stopwatch.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/fusion/quality.hpp"

namespace semanticmesh::eval {
namespace {

constexpr const char* kClosingGroup = "closing";
// Sample spacings of β, as `fuse` measures it: per component and for the building.
constexpr double kComponentSpacing = 0.05, kBuildingSpacing = 0.25;

Vec3 centroid(const MeshSoup& s, size_t f) {
  const Tri& t = s.triangles[f];
  return scale(add(add(s.positions[t[0]], s.positions[t[1]]), s.positions[t[2]]), 1.0 / 3);
}
Vec3 unit_normal(const MeshSoup& s, size_t f) {
  const Tri& t = s.triangles[f];
  const Vec3 n =
      cross(sub(s.positions[t[1]], s.positions[t[0]]), sub(s.positions[t[2]], s.positions[t[0]]));
  const double l = norm(n);
  return l > 0 ? scale(n, 1.0 / l) : Vec3{0, 0, 0};
}
double face_quality(const MeshSoup& s, size_t f) {
  const Tri& t = s.triangles[f];
  return fusion::triangle_quality(s.positions[t[0]], s.positions[t[1]], s.positions[t[2]]);
}

// The faces `keep` says, positions renumbered, groups kept by name; materials and
// texture coordinates as they were.
MeshSoup subset(const MeshSoup& soup, const std::vector<bool>& keep) {
  MeshSoup out;
  out.frame = soup.frame;
  out.materials = soup.materials;
  out.material_libraries = soup.material_libraries;
  out.texcoords = soup.texcoords;
  std::vector<int32_t> index(soup.positions.size(), kNone);
  std::vector<int32_t> group(soup.groups.size(), kNone);
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    if (!keep[f]) continue;
    Tri t = soup.triangles[f];
    for (int32_t& v : t) {
      if (index[v] == kNone) {
        index[v] = static_cast<int32_t>(out.positions.size());
        out.positions.push_back(soup.positions[v]);
      }
      v = index[v];
    }
    int32_t g = soup.face_group[f];
    if (g != kNone) {
      if (group[g] == kNone) group[g] = out.group_index(soup.groups[g].name);
      g = group[g];
    }
    out.add_triangle(t, soup.face_material[f], g, soup.triangle_texcoords[f]);
  }
  return out;
}

// Every face cut by edge midpoints (1 -> 4) until its longest edge is at most
// `max_edge`: positions only, groups kept.
MeshSoup refine_for_sampling(const MeshSoup& soup, double max_edge) {
  MeshSoup out;
  out.groups = soup.groups;
  std::vector<std::array<Vec3, 3>> stack;
  for (size_t f = 0; f < soup.face_count(); ++f) {
    const Tri& t = soup.triangles[f];
    stack.push_back({soup.positions[t[0]], soup.positions[t[1]], soup.positions[t[2]]});
    while (!stack.empty()) {
      const auto [a, b, c] = stack.back();
      stack.pop_back();
      const double longest = std::max({distance(a, b), distance(b, c), distance(c, a)});
      if (!(longest > max_edge) || stack.size() > 100000) {
        const auto base = static_cast<int32_t>(out.positions.size());
        out.positions.insert(out.positions.end(), {a, b, c});
        out.add_triangle({base, base + 1, base + 2}, kNone, soup.face_group[f]);
        continue;
      }
      const Vec3 ab = scale(add(a, b), 0.5), bc = scale(add(b, c), 0.5), ca = scale(add(c, a), 0.5);
      stack.push_back({a, ab, ca});
      stack.push_back({ab, b, bc});
      stack.push_back({ca, bc, c});
      stack.push_back({ab, bc, ca});
    }
  }
  return out;
}

// Face centroids bucketed in a uniform grid, for "faces near a point" queries.
class CentroidGrid {
 public:
  CentroidGrid(const MeshSoup& soup, double cell) : cell_(cell) {
    centroids_.reserve(soup.triangles.size());
    for (size_t f = 0; f < soup.triangles.size(); ++f) {
      centroids_.push_back(centroid(soup, f));
      cells_[key(centroids_.back())].push_back(static_cast<uint32_t>(f));
    }
  }
  template <class F>
  void near(const Vec3& c, double radius, F&& visit) const {
    const auto lo = cell_of(sub(c, {radius, radius, radius}));
    const auto hi = cell_of(add(c, {radius, radius, radius}));
    for (int64_t x = lo[0]; x <= hi[0]; ++x) {
      for (int64_t y = lo[1]; y <= hi[1]; ++y) {
        for (int64_t z = lo[2]; z <= hi[2]; ++z) {
          auto it = cells_.find(pack({x, y, z}));
          if (it == cells_.end()) continue;
          for (uint32_t f : it->second) {
            if (distance(centroids_[f], c) <= radius) visit(f);
          }
        }
      }
    }
  }

 private:
  std::array<int64_t, 3> cell_of(const Vec3& p) const {
    return {static_cast<int64_t>(std::floor(p[0] / cell_)),
            static_cast<int64_t>(std::floor(p[1] / cell_)),
            static_cast<int64_t>(std::floor(p[2] / cell_))};
  }
  static uint64_t pack(const std::array<int64_t, 3>& c) {
    const auto p = [](int64_t v) {
      return static_cast<uint64_t>(v + (int64_t{1} << 20)) & 0x1FFFFF;
    };
    return p(c[0]) | p(c[1]) << 21 | p(c[2]) << 42;
  }
  uint64_t key(const Vec3& p) const { return pack(cell_of(p)); }
  double cell_;
  std::vector<Vec3> centroids_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

// Fills the building's holes once for the baselines, marking the new faces "closing".
void ensure_closing(Closing& c, const MeshSoup& soup) {
  if (c.done) return;
  c.done = true;
  const auto start = Clock::now();
  Result<baselines::HoleFilling> filled = baselines::close_holes(soup);
  c.seconds = seconds_since(start);
  if (!filled) {
    c.problem = filled.diagnostics.empty() ? "close_holes failed"
                                           : filled.diagnostics.items().front().message;
    c.soup = soup;
    return;
  }
  for (const Diagnostic& d : filled.diagnostics) {
    if (c.problem.empty()) c.problem = d.message;  // a hole that could not be filled
  }
  c.soup = std::move(filled->soup);
  c.holes = filled->holes;
  c.holes_filled = filled->holes_filled;
  c.faces_added = filled->faces_added;
  const int32_t g = c.soup.group_index(kClosingGroup);
  for (size_t f = soup.face_count(); f < c.soup.face_count(); ++f)
    c.soup.face_group[f] = g;
}

// Faces of `out` that stand for the closing: within `reach` of a closing face and facing
// the same way (a voxel mesh re-makes the filled floor; walls above it stay).
std::vector<bool> near_closing(const MeshSoup& out, const MeshSoup& closed, double reach) {
  std::vector<bool> hit(out.face_count(), false);
  const int32_t g = [&] {
    for (size_t i = 0; i < closed.groups.size(); ++i) {
      if (closed.groups[i].name == kClosingGroup) return static_cast<int32_t>(i);
    }
    return kNone;
  }();
  if (g == kNone) return hit;
  std::vector<size_t> faces;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (size_t f = 0; f < closed.face_count(); ++f) {
    if (closed.face_group[f] != g) continue;
    faces.push_back(f);
    for (int32_t v : closed.triangles[f]) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], closed.positions[v][k] - reach);
        hi[k] = std::max(hi[k], closed.positions[v][k] + reach);
      }
    }
  }
  for (size_t f = 0; f < out.face_count(); ++f) {
    const Vec3 c = centroid(out, f);
    if (c[0] < lo[0] || c[1] < lo[1] || c[2] < lo[2] || c[0] > hi[0] || c[1] > hi[1] ||
        c[2] > hi[2])
      continue;
    const Vec3 n = unit_normal(out, f);
    for (size_t k : faces) {
      const Tri& t = closed.triangles[k];
      const Vec3 &a = closed.positions[t[0]], &b = closed.positions[t[1]],
                 &d = closed.positions[t[2]];
      if (dot(n, unit_normal(closed, k)) > 0.5 &&
          distance(c, closest_point_on_triangle(c, a, b, d)) <= reach) {
        hit[f] = true;
        break;
      }
    }
  }
  return hit;
}

double radius_of(const Placement& p) {
  return fusion::FuseOptions{}.radius_factor * 0.5 * std::hypot(p.width, p.height);
}

// A fused component's group is intact when it is one closed-rim disk (edge-connected, one
// border loop, V - E + F = 1, manifold, consistently oriented) with at least the library
// component's faces, and the method kept its shape.
bool intact_disk(const MeshSoup& group, size_t library_faces, bool shape_kept) {
  const TopologyReport t = analyze_topology(group);
  const auto euler = static_cast<long>(group.positions.size()) - static_cast<long>(t.edges) +
                     static_cast<long>(group.face_count());
  return group.face_count() > 0 && group.face_count() >= library_faces && t.components == 1 &&
         t.border_loops == 1 && t.non_manifold_edges == 0 && t.non_manifold_vertices == 0 &&
         t.inconsistent_edges == 0 && euler == 1 && shape_kept;
}

// One method's run measured by the rules compare.hpp states, step by step into m_: each
// component, the averages over them, the whole output, the faces around the components,
// and beta for the building.
class Measurer {
 public:
  Measurer(const MethodRun& run, const pipeline::BuildingInput& in, const Selection& sel)
      : run_(run),
        in_(in),
        sel_(sel),
        out_(run.out),
        cell_(grid_cell(in, sel)),
        out_grid_(out_, cell_),
        quality_(out_.face_count()),
        near_out_(out_.face_count(), false) {
    for (const Component& c : in.library)
      library_faces_[c.spec.name] = c.mesh.face_count();
    for (size_t f = 0; f < out_.face_count(); ++f)
      quality_[f] = face_quality(out_, f);
  }

  // Once per Measurer, which it uses up (the metrics are moved out): on a temporary only.
  MethodMetrics measure() && {
    m_.placements = sel_.placements.size();
    for (size_t k = 0; k < sel_.placements.size(); ++k)
      m_.components.push_back(component(in_.local[sel_.placements[k]], run_.components[k]));
    averages();
    whole_output();
    around_components();
    building_beta();
    return std::move(m_);
  }

 private:
  // The grid's cell: at least the largest radius of alpha, so a query spans few cells.
  static double grid_cell(const pipeline::BuildingInput& in, const Selection& sel) {
    double cell = 0.5;
    for (size_t i : sel.placements)
      cell = std::max(cell, radius_of(in.local[i]));
    return cell;
  }

  // The placement's outcome counted, and what is measured of it.
  ComponentMetrics component(const Placement& p, const ComponentOutcome& o) {
    using Status = fusion::Outcome::Status;
    ComponentMetrics c;
    const bool fused = o.status == Status::Fused;
    m_.fused += fused;
    m_.rejected += o.status == Status::Rejected;
    m_.failed += o.status == Status::Failed;
    c.near_quality = quality_around(p);
    if (fused && !o.group.empty()) measure_group(p, o, c);
    c.alpha = c.intact ? c.near_quality : 0;
    m_.intact += c.intact;
    alpha_sum_ += c.alpha;
    m_.seconds_total += o.seconds;
    return c;
  }

  // The mean quality of the output faces within alpha's radius of the placement, which
  // are marked as near a component.
  double quality_around(const Placement& p) {
    double q_sum = 0;
    size_t q_n = 0;
    out_grid_.near(p.centre, radius_of(p), [&](uint32_t f) {
      q_sum += quality_[f];
      ++q_n;
      near_out_[f] = true;
    });
    return q_n ? q_sum / static_cast<double>(q_n) : 0;
  }

  // A fused component's group: its faces, whether it is intact, its beta against the
  // same group of the reference (when there is one, and it has the group).
  void measure_group(const Placement& p, const ComponentOutcome& o, ComponentMetrics& c) {
    library_faces_fused_ += library_faces_[p.component];
    const MeshSoup group = fusion::extract_group(out_, o.group);
    c.group_faces = group.face_count();
    c.intact = intact_disk(group, library_faces_[p.component], o.shape_kept);
    if (!in_.reference || c.group_faces == 0) return;
    const MeshSoup ref = fusion::extract_group(*in_.reference, o.group);
    if (ref.triangles.empty()) return;
    c.beta = fusion::hausdorff_distance(group, ref, {kComponentSpacing});
    ++m_.beta_measured;
    beta_sum_ += c.beta;
    m_.beta_component_max = std::max(m_.beta_component_max, c.beta);
  }

  // Per placement (0 without any); the setup counts once, in the total only.
  void averages() {
    const auto n = static_cast<double>(std::max<size_t>(1, m_.placements));
    m_.success_rate = m_.placements ? static_cast<double>(m_.intact) / n : 0;
    m_.alpha = m_.placements ? alpha_sum_ / n : 0;
    m_.seconds_per_component = m_.placements ? m_.seconds_total / n : 0;
    m_.seconds_total += run_.setup_seconds;
    if (m_.beta_measured)
      m_.beta_component_mean = beta_sum_ / static_cast<double>(m_.beta_measured);
  }

  // Gamma and the quality of every output face.
  void whole_output() {
    m_.faces_out = out_.face_count();
    m_.gamma = fusion::face_count_ratio(out_.face_count(), in_.input_faces, library_faces_fused_);
    const fusion::QualityStats q = fusion::triangle_quality_stats(out_);
    m_.quality_mean = q.mean;
    m_.quality_min = q.min;
    m_.slivers = q.below_0_1;
  }

  // The faces near a component, and of those the surface's (no component group) and the
  // components' own.
  void around_components() {
    double near_sum = 0;
    m_.near_quality_min = out_.face_count() ? 1.0 : 0.0;
    double surface_sum = 0;
    for (size_t f = 0; f < out_.face_count(); ++f) {
      if (!near_out_[f]) continue;
      ++m_.near_faces;
      near_sum += quality_[f];
      m_.near_quality_min = std::min(m_.near_quality_min, quality_[f]);
      m_.near_slivers += quality_[f] < 0.1;
      const int32_t g = out_.face_group[f];
      if (g != kNone && out_.groups[g].instance >= 0) {
        m_.component_slivers += quality_[f] < 0.1;
      } else {
        ++m_.surface_faces;
        surface_sum += quality_[f];
        m_.surface_slivers += quality_[f] < 0.1;
      }
    }
    m_.near_quality_mean = m_.near_faces ? near_sum / static_cast<double>(m_.near_faces) : 0;
    m_.surface_quality_mean =
        m_.surface_faces ? surface_sum / static_cast<double>(m_.surface_faces) : 0;
    if (!m_.near_faces) m_.near_quality_min = 0;
  }

  // Against the reference, and away from the components both ways: the output there
  // against the whole input, and the input there against the whole output.
  void building_beta() {
    if (in_.reference)
      m_.beta_building = fusion::hausdorff_distance(out_, *in_.reference, {kBuildingSpacing});
    const MeshSoup out_away = away_from_components(out_), in_away = away_from_components(in_.soup);
    const double a = out_away.triangles.empty()
                         ? 0.0
                         : fusion::one_sided_hausdorff(out_away, in_.soup, {kBuildingSpacing});
    const double b = in_away.triangles.empty()
                         ? 0.0
                         : fusion::one_sided_hausdorff(in_away, out_, {kBuildingSpacing});
    m_.beta_away = std::max(a, b);
  }

  // `soup` away from every component. Faces are cut small first, so a big photogrammetric
  // triangle the rim cut into counts only where it lies away.
  MeshSoup away_from_components(const MeshSoup& soup) const {
    const MeshSoup pieces = refine_for_sampling(soup, 2 * kBuildingSpacing);
    std::vector<bool> keep(pieces.face_count(), true);
    const CentroidGrid grid(pieces, cell_ + 2 * kBuildingSpacing);
    for (size_t i : sel_.placements) {
      grid.near(in_.local[i].centre, radius_of(in_.local[i]) + 2 * kBuildingSpacing,
                [&](uint32_t f) { keep[f] = false; });
    }
    return subset(pieces, keep);
  }

  const MethodRun& run_;
  const pipeline::BuildingInput& in_;
  const Selection& sel_;
  const MeshSoup& out_;
  const double cell_;
  const CentroidGrid out_grid_;
  std::vector<double> quality_;  // per output face
  std::vector<bool> near_out_;   // per output face: within alpha's radius of a placement
  std::map<std::string, size_t> library_faces_;  // per component name
  MethodMetrics m_;
  size_t library_faces_fused_ = 0;
  double alpha_sum_ = 0, beta_sum_ = 0;
};

}  // namespace

std::vector<MethodSpec> parse_methods(const std::string& methods, const std::string& voxel_sizes,
                                      std::string& error) {
  std::vector<MethodSpec> out;
  std::vector<double> sizes;
  for (std::string_view s : split(voxel_sizes, ",")) {
    double h = 0;
    if (!parse_double(trim(s), h) || !(h > 0) || !std::isfinite(h)) {
      error = "--voxel-sizes: '" + std::string(trim(s)) + "' is not a positive number of metres";
      return {};
    }
    sizes.push_back(h);
  }
  std::vector<std::string> seen;
  for (std::string_view part : split(methods, ",")) {
    const std::string name(trim(part));
    if (name.empty()) continue;
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
      error = "--methods: '" + name + "' is listed twice";
      return {};
    }
    seen.push_back(name);
    MethodSpec m;
    m.label = m.slug = name;
    if (name == "ours") {
      m.kind = MethodSpec::Kind::Ours;
    } else if (name == "retriangulate") {
      m.kind = MethodSpec::Kind::Retriangulate;
    } else if (name == "planar") {
      m.kind = MethodSpec::Kind::Planar;
    } else if (name == "boolean") {
      m.kind = MethodSpec::Kind::Boolean;
    } else if (name == "voxel") {
      if (sizes.empty()) {
        error = "--methods voxel needs at least one --voxel-sizes value";
        return {};
      }
      for (double h : sizes) {
        MethodSpec v;
        v.kind = MethodSpec::Kind::Voxel;
        v.voxel_size = h;
        v.label = "voxel " + format_double(h) + " m";
        v.slug = "voxel_" + format_double(h);
        out.push_back(v);
      }
      continue;
    } else {
      error = "--methods: unknown method '" + name +
              "' (known: ours, voxel, boolean, retriangulate, planar)";
      return {};
    }
    out.push_back(m);
  }
  if (out.empty()) error = "--methods: no method given";
  return out;
}

Selection select_placements(const pipeline::BuildingInput& in, const std::string& building,
                            double max_distance) {
  Selection s;
  std::map<std::string, SemanticClass> class_of;
  for (const Component& c : in.library)
    class_of[c.spec.name] = c.spec.semantic;
  std::optional<Mesh> copy;
  std::optional<fusion::Fuser> probe;  // only for its distance queries, on a copy
  if (building.empty()) {
    copy = in.mesh;
    probe.emplace(*copy, std::vector<Component>{});
  }
  int instances[kSemanticClassCount] = {};
  for (size_t i = 0; i < in.local.size(); ++i) {
    const Placement& p = in.local[i];
    if (!building.empty()) {
      if (p.building != building) continue;
    } else if (!(probe->distance_to_surface(p.centre, max_distance) <= max_distance)) {
      continue;
    }
    const auto it = class_of.find(p.component);
    const SemanticClass c = it == class_of.end() ? SemanticClass::Unclassified : it->second;
    s.placements.push_back(i);
    s.instances.push_back(++instances[static_cast<int>(c)]);
  }
  return s;
}

MethodRun run_method(const MethodSpec& spec, const pipeline::BuildingInput& in,
                     const Selection& sel, Closing& closing) {
  MethodRun run;
  run.spec = spec;
  using Kind = MethodSpec::Kind;
  if (spec.kind == Kind::Ours || spec.kind == Kind::Retriangulate || spec.kind == Kind::Planar) {
    Mesh mesh = in.mesh;  // every method starts from the same building
    fusion::FuseOptions o;
    o.frames = in.frames;
    if (spec.kind == Kind::Retriangulate)
      o.embedding = fusion::FuseOptions::Embedding::Retriangulate;
    if (spec.kind == Kind::Planar)
      o.parameterization = fusion::FuseOptions::Parameterization::PlanarProjection;
    const auto start = Clock::now();
    fusion::Fuser fuser(mesh, in.library, o);
    run.setup_seconds = seconds_since(start);
    for (size_t k = 0; k < sel.placements.size(); ++k) {
      const fusion::ComponentResult r = fuser.fuse(in.local[sel.placements[k]], sel.instances[k]);
      run.components.push_back({r, r.group, r.frames, r.seconds,
                                r.status != fusion::Outcome::Status::Fused || r.intact});
    }
    run.out = to_soup(mesh);
    fusion::group_surfaces_by_normal(run.out);
    return run;
  }

  ensure_closing(closing, in.soup);
  run.note = "the building closed first with close_holes (" + std::to_string(closing.holes_filled) +
             " of " + std::to_string(closing.holes) + " holes, " +
             std::to_string(closing.faces_added) + " faces, left out of the measures)";
  if (!closing.problem.empty()) run.note += "; " + closing.problem;
  auto record = [&](const baselines::BaselineResult& r) {
    run.components.push_back({r, r.group, std::string(), r.seconds});
  };
  MeshSoup out;
  std::vector<bool> drop;
  if (spec.kind == Kind::Boolean) {
    baselines::BooleanFuser fuser(closing.soup, in.library);
    run.setup_seconds = closing.seconds + fuser.setup_seconds();
    if (!fuser.problem().empty()) run.note += "; " + fuser.problem();
    for (size_t k = 0; k < sel.placements.size(); ++k)
      record(fuser.fuse(in.local[sel.placements[k]], sel.instances[k]));
    out = fuser.mesh();
    // The filled faces keep their group through the Boolean.
    drop.assign(out.face_count(), false);
    for (size_t f = 0; f < out.face_count(); ++f) {
      const int32_t g = out.face_group[f];
      drop[f] = g != kNone && out.groups[g].name == kClosingGroup;
    }
  } else {
    baselines::VoxelOptions o;
    o.voxel_size = spec.voxel_size;
    baselines::VoxelFuser fuser(closing.soup, in.library, o);
    run.setup_seconds = closing.seconds + fuser.level_set_seconds() + fuser.mesh_seconds();
    if (!fuser.problem().empty()) run.note += "; " + fuser.problem();
    for (size_t k = 0; k < sel.placements.size(); ++k)
      record(fuser.fuse(in.local[sel.placements[k]], sel.instances[k]));
    out = fuser.mesh();
    drop = near_closing(out, closing.soup, spec.voxel_size);
  }
  for (bool d : drop)
    run.closing_faces += d;
  std::vector<bool> keep(drop.size());
  for (size_t f = 0; f < drop.size(); ++f)
    keep[f] = !drop[f];
  MeshSoup kept = subset(out, keep);
  kept.frame = in.soup.frame;
  fusion::group_surfaces_by_normal(kept);
  run.out = std::move(kept);
  return run;
}

MethodMetrics measure(const MethodRun& run, const pipeline::BuildingInput& in,
                      const Selection& sel) {
  return Measurer(run, in, sel).measure();
}

}  // namespace semanticmesh::eval
