#include "triangulate_domain.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <list>

namespace semanticmesh::synth::detail {

Ring wall_outline(const std::vector<double>& bottom, const std::vector<double>& top,
                  const std::vector<double>& z_breaks, double length, double base_z,
                  double eave_z) {
  Ring outline;
  for (size_t i = 0; i + 1 < bottom.size(); ++i)
    outline.push_back({bottom[i], base_z});
  for (size_t j = 0; j + 1 < z_breaks.size(); ++j)
    outline.push_back({length, z_breaks[j]});
  for (size_t i = top.size() - 1; i > 0; --i)
    outline.push_back({top[i], eave_z});
  for (size_t j = z_breaks.size() - 1; j > 0; --j)
    outline.push_back({0.0, z_breaks[j]});
  return outline;
}
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int32_t, K>;
struct FaceInfo {
  int nesting = -1;
};
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

// Nesting levels by flooding across constrained edges (CGAL's polygon_triangulation
// example): odd levels are inside the domain.
void mark_domains(Cdt& cdt) {
  std::list<Cdt::Edge> border;
  auto flood = [&](Cdt::Face_handle start, int level) {
    std::list<Cdt::Face_handle> queue{start};
    while (!queue.empty()) {
      Cdt::Face_handle f = queue.front();
      queue.pop_front();
      if (f->info().nesting != -1) continue;
      f->info().nesting = level;
      for (int i = 0; i < 3; ++i) {
        Cdt::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(f, i)))
          border.push_back(Cdt::Edge(f, i));
        else
          queue.push_back(n);
      }
    }
  };
  flood(cdt.infinite_face(), 0);
  while (!border.empty()) {
    const Cdt::Edge e = border.front();
    border.pop_front();
    Cdt::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) flood(n, e.first->info().nesting + 1);
  }
}

}  // namespace

std::vector<std::array<int32_t, 3>> triangulate_domain(const std::vector<Ring>& rings,
                                                       const std::vector<Point2>& points,
                                                       bool coherent) {
  Cdt cdt;
  int32_t next = 0;
  for (const Ring& ring : rings) {
    std::vector<Cdt::Vertex_handle> vs;
    for (const Point2& p : ring) {
      Cdt::Vertex_handle v = cdt.insert(K::Point_2(p[0], p[1]));
      v->info() = next++;
      vs.push_back(v);
    }
    for (size_t i = 0; i < vs.size(); ++i)
      cdt.insert_constraint(vs[i], vs[(i + 1) % vs.size()]);
  }
  Cdt::Face_handle hint;
  for (const Point2& p : points) {
    Cdt::Vertex_handle v = coherent && hint != Cdt::Face_handle()
                               ? cdt.insert(K::Point_2(p[0], p[1]), hint)
                               : cdt.insert(K::Point_2(p[0], p[1]));
    v->info() = next++;
    hint = v->face();
  }
  std::vector<std::array<int32_t, 3>> out;
  // Crossing constraints would have added vertices of their own: refuse, do not guess.
  if (cdt.number_of_vertices() != static_cast<size_t>(next)) return out;
  mark_domains(cdt);
  for (Cdt::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().nesting % 2 != 1) continue;
    out.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  return out;
}

}  // namespace semanticmesh::synth::detail
