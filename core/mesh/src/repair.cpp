#include "semanticmesh/mesh/repair.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <algorithm>
#include <set>

#include "semanticmesh/core/soup_edit.hpp"

namespace semanticmesh {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
namespace PMP = CGAL::Polygon_mesh_processing;

std::string count_of(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

void merge_duplicate_vertices(MeshSoup& soup, RepairReport& report) {
  report.merged_vertices = merge_identical_positions(soup);
}

// Keeps the faces `keep` says, in order, with all their per-face attributes.
void filter_faces(MeshSoup& soup, const std::vector<bool>& keep, std::vector<int32_t>& origin) {
  size_t out = 0;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    if (!keep[f]) continue;
    soup.triangles[out] = soup.triangles[f];
    soup.triangle_texcoords[out] = soup.triangle_texcoords[f];
    soup.triangle_normals[out] = soup.triangle_normals[f];
    soup.face_material[out] = soup.face_material[f];
    soup.face_group[out] = soup.face_group[f];
    origin[out] = origin[f];
    ++out;
  }
  soup.triangles.resize(out);
  soup.triangle_texcoords.resize(out);
  soup.triangle_normals.resize(out);
  soup.face_material.resize(out);
  soup.face_group.resize(out);
  origin.resize(out);
}

void remove_bad_faces(MeshSoup& soup, const RepairOptions& options, RepairReport& report) {
  std::vector<bool> keep(soup.triangles.size(), true);
  std::set<Tri> seen;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const Tri& t = soup.triangles[f];
    if (options.remove_degenerate_faces) {
      const bool repeated = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
      const auto& a = soup.positions[t[0]];
      const auto& b = soup.positions[t[1]];
      const auto& c = soup.positions[t[2]];
      if (repeated || CGAL::collinear(K::Point_3(a[0], a[1], a[2]), K::Point_3(b[0], b[1], b[2]),
                                      K::Point_3(c[0], c[1], c[2]))) {
        keep[f] = false;
        ++report.degenerate_faces;
        continue;
      }
    }
    if (options.remove_duplicate_faces) {
      Tri s = t;
      std::sort(s.begin(), s.end());
      if (!seen.insert(s).second) {
        keep[f] = false;
        ++report.duplicate_faces;
      }
    }
  }
  filter_faces(soup, keep, report.face_origin);
}

// Records what CGAL's orienter does, so per-corner attributes can follow their corners.
// CGAL copies the visitor: it holds pointers to our state.
struct OrientationRecorder : PMP::Default_orientation_visitor {
  std::vector<bool>* reversed = nullptr;
  std::vector<size_t>* duplicate_of = nullptr;  // new point index -> original index
  size_t original_count = 0;
  void polygon_orientation_reversed(std::size_t p) { (*reversed)[p] = !(*reversed)[p]; }
  void duplicated_vertex(std::size_t from, std::size_t to) {
    if (to >= duplicate_of->size()) duplicate_of->resize(to + 1);
    (*duplicate_of)[to] = from < original_count ? from : (*duplicate_of)[from];
  }
};

void make_manifold(MeshSoup& soup, RepairReport& report) {
  std::vector<K::Point_3> points;
  points.reserve(soup.positions.size());
  for (const Vec3& p : soup.positions)
    points.emplace_back(p[0], p[1], p[2]);
  std::vector<std::array<std::size_t, 3>> polygons(soup.triangles.size());
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k)
      polygons[f][k] = static_cast<size_t>(soup.triangles[f][k]);
  }
  std::vector<bool> reversed(polygons.size(), false);
  std::vector<size_t> duplicate_of;
  OrientationRecorder recorder;
  recorder.reversed = &reversed;
  recorder.duplicate_of = &duplicate_of;
  recorder.original_count = points.size();
  PMP::orient_polygon_soup(points, polygons, CGAL::parameters::visitor(recorder));

  report.split_vertices = points.size() - soup.positions.size();
  for (size_t i = soup.positions.size(); i < points.size(); ++i) {
    soup.positions.push_back(soup.positions[duplicate_of.at(i)]);
  }
  for (size_t f = 0; f < polygons.size(); ++f) {
    for (int k = 0; k < 3; ++k)
      soup.triangles[f][k] = static_cast<int32_t>(polygons[f][k]);
    if (reversed[f]) {
      // std::reverse on the polygon: corner k now holds what corner 2 - k held.
      ++report.reversed_faces;
      std::swap(soup.triangle_texcoords[f][0], soup.triangle_texcoords[f][2]);
      std::swap(soup.triangle_normals[f][0], soup.triangle_normals[f][2]);
    }
  }
}

}  // namespace

bool RepairReport::changed() const {
  return merged_vertices + degenerate_faces + duplicate_faces + split_vertices + reversed_faces > 0;
}

std::string RepairReport::summary() const {
  if (!changed()) return "nothing to repair";
  return "merged " + count_of(merged_vertices, "duplicate vertex", "duplicate vertices") +
         ", removed " + count_of(degenerate_faces, "degenerate face", "degenerate faces") +
         " and " + count_of(duplicate_faces, "duplicate face", "duplicate faces") + ", added " +
         count_of(split_vertices, "vertex copy", "vertex copies") +
         " to split non-manifold vertices, reversed " + count_of(reversed_faces, "face", "faces");
}

RepairReport repair_soup(MeshSoup& soup, const RepairOptions& options) {
  RepairReport report;
  report.face_origin.resize(soup.triangles.size());
  for (size_t f = 0; f < report.face_origin.size(); ++f)
    report.face_origin[f] = static_cast<int32_t>(f);
  if (options.merge_duplicate_vertices) merge_duplicate_vertices(soup, report);
  if (options.remove_degenerate_faces || options.remove_duplicate_faces)
    remove_bad_faces(soup, options, report);
  if (options.make_manifold) make_manifold(soup, report);
  return report;
}

bool is_polygon_mesh(const MeshSoup& soup) {
  return PMP::is_polygon_soup_a_polygon_mesh(soup.triangles);
}

}  // namespace semanticmesh
