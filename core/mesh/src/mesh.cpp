#include "semanticmesh/mesh/mesh.hpp"

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <bit>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "semanticmesh/core/topology.hpp"

namespace semanticmesh {

Mesh::Mesh() {
  bind_properties();
}

Mesh::Mesh(const Mesh& other)
    : sm_(other.sm_),
      materials_(other.materials_),
      groups_(other.groups_),
      material_libraries_(other.material_libraries_),
      frame_(other.frame_) {
  bind_properties();
}

Mesh& Mesh::operator=(const Mesh& other) {
  if (this != &other) {
    sm_ = other.sm_;
    materials_ = other.materials_;
    groups_ = other.groups_;
    material_libraries_ = other.material_libraries_;
    frame_ = other.frame_;
    bind_properties();
  }
  return *this;
}

Mesh::Mesh(Mesh&& other) noexcept
    : sm_(std::move(other.sm_)),
      materials_(std::move(other.materials_)),
      groups_(std::move(other.groups_)),
      material_libraries_(std::move(other.material_libraries_)),
      frame_(std::move(other.frame_)) {
  bind_properties();
  other.bind_properties();
}

Mesh& Mesh::operator=(Mesh&& other) noexcept {
  if (this != &other) {
    sm_ = std::move(other.sm_);
    materials_ = std::move(other.materials_);
    groups_ = std::move(other.groups_);
    material_libraries_ = std::move(other.material_libraries_);
    frame_ = std::move(other.frame_);
    bind_properties();
    other.bind_properties();
  }
  return *this;
}

// Property maps point into the mesh's storage: after a copy or move they are looked up
// (or created) again by name.
void Mesh::bind_properties() {
  uv_ = sm_.add_property_map<HalfedgeIndex, Vec2>("h:uv", no_uv()).first;
  material_ = sm_.add_property_map<FaceIndex, int32_t>("f:material", kNone).first;
  group_ = sm_.add_property_map<FaceIndex, int32_t>("f:group", kNone).first;
}

bool Mesh::has_uv(const Vec2& uv) {
  return !std::isnan(uv[0]);
}

Vec2 Mesh::no_uv() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan};
}

Result<Mesh> build_mesh(const MeshSoup& soup) {
  if (const std::string bad = check_invariants(soup); !bad.empty()) {
    return make_error<Mesh>("", 0, "inconsistent mesh data: " + bad);
  }
  if (!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(soup.triangles)) {
    const TopologyReport t = analyze_topology(soup);
    return make_error<Mesh>(
        "", 0,
        "not an oriented 2-manifold (" + std::to_string(t.non_manifold_edges) +
            " non-manifold edges, " + std::to_string(t.non_manifold_vertices) +
            " non-manifold vertices, " + std::to_string(t.inconsistent_edges) +
            " inconsistently oriented edges, " + std::to_string(t.degenerate_faces) +
            " degenerate faces); repair it first (e.g. `semanticmesh convert --repair`)");
  }

  Mesh mesh;
  SurfaceMesh& sm = mesh.surface();
  sm.reserve(soup.positions.size(), soup.triangles.size() * 3 / 2 + 3, soup.triangles.size());
  for (const Vec3& p : soup.positions)
    sm.add_vertex(Point3(p[0], p[1], p[2]));

  const auto uv = mesh.uv();
  const auto material = mesh.material();
  const auto group = mesh.group();
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const Tri& t = soup.triangles[f];
    const FaceIndex face = sm.add_face(VertexIndex(t[0]), VertexIndex(t[1]), VertexIndex(t[2]));
    if (face == SurfaceMesh::null_face()) {
      return make_error<Mesh>("", 0,
                              "face " + std::to_string(f) + " cannot be added to a 2-manifold");
    }
    material[face] = soup.face_material[f];
    group[face] = soup.face_group[f];
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(face), sm)) {
      const auto target = static_cast<int32_t>(sm.target(h).idx());
      for (int k = 0; k < 3; ++k) {
        const int32_t ti = soup.triangle_texcoords[f][k];
        if (t[k] == target && ti != kNone) uv[h] = soup.texcoords[ti];
      }
    }
  }
  mesh.materials() = soup.materials;
  mesh.groups() = soup.groups;
  mesh.material_libraries() = soup.material_libraries;
  mesh.frame() = soup.frame;
  return make_result(std::move(mesh), {});
}

MeshSoup to_soup(const Mesh& mesh) {
  const SurfaceMesh& sm = mesh.surface();
  MeshSoup soup;
  std::vector<int32_t> vertex_id(sm.num_vertices(), kNone);
  soup.positions.reserve(sm.number_of_vertices());
  for (VertexIndex v : sm.vertices()) {
    vertex_id[v.idx()] = static_cast<int32_t>(soup.positions.size());
    const Point3& p = sm.point(v);
    soup.positions.push_back({p.x(), p.y(), p.z()});
  }

  // Texture coordinates are per corner in the mesh; the soup shares equal values.
  struct BitsHash {
    size_t operator()(const std::pair<uint64_t, uint64_t>& k) const {
      return std::hash<uint64_t>()(k.first * 0x9E3779B97F4A7C15ull ^ k.second);
    }
  };
  std::unordered_map<std::pair<uint64_t, uint64_t>, int32_t, BitsHash> uv_id;
  const auto uv = mesh.uv();
  const auto material = mesh.material();
  const auto group = mesh.group();
  for (FaceIndex f : sm.faces()) {
    Tri t{}, tuv{kNone, kNone, kNone};
    int k = 0;
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
      if (k == 3) break;  // the mesh is triangular by construction
      t[k] = vertex_id[sm.target(h).idx()];
      const Vec2& c = uv[h];
      if (Mesh::has_uv(c)) {
        const auto key =
            std::make_pair(std::bit_cast<uint64_t>(c[0]), std::bit_cast<uint64_t>(c[1]));
        auto [it, inserted] = uv_id.try_emplace(key, static_cast<int32_t>(soup.texcoords.size()));
        if (inserted) soup.texcoords.push_back(c);
        tuv[k] = it->second;
      }
      ++k;
    }
    soup.add_triangle(t, material[f], group[f], tuv);
  }
  soup.materials = mesh.materials();
  soup.groups = mesh.groups();
  soup.material_libraries = mesh.material_libraries();
  soup.frame = mesh.frame();
  return soup;
}

}  // namespace semanticmesh
