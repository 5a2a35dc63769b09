#include "osgb_geometry.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <osg/PrimitiveSet>
#include <vector>

namespace semanticmesh::io::detail {
namespace {

using Corner = std::array<uint32_t, 3>;

// The vertex indices of one run of a primitive set, in order. DrawArrays indices only
// grow, so a run past the vertex array is cut there (a corrupt count of 2^31 is not
// walked); the cut corners are counted as out of range by the caller's check.
void run_indices(const osg::PrimitiveSet& p, size_t vertex_count, std::vector<uint32_t>& out) {
  out.clear();
  const unsigned n = p.getNumIndices();
  const bool arrays = p.getType() == osg::PrimitiveSet::DrawArraysPrimitiveType;
  for (unsigned i = 0; i < n; ++i) {
    const unsigned index = p.index(i);
    if (arrays && index >= vertex_count) {
      out.push_back(static_cast<uint32_t>(vertex_count));  // one out-of-range corner
      break;
    }
    out.push_back(index);
  }
}

// The triangles of one run in `mode`, as OpenGL draws them. Written here rather than
// through osg::TriangleIndexFunctor: that reads past the end of a run whose length does
// not fit its mode (4 indices of TRIANGLES), which a corrupt file can have. Strips and
// fans drop the triangles with a repeated index (the stitches joining strips).
// false: the mode draws no triangles (points, lines, patches).
bool triangulate(GLenum mode, const std::vector<uint32_t>& v, std::vector<Corner>& out) {
  const size_t n = v.size();
  auto add = [&](uint32_t a, uint32_t b, uint32_t c, bool drop_degenerate) {
    if (drop_degenerate && (a == b || b == c || a == c)) return;
    out.push_back({a, b, c});
  };
  switch (mode) {
    case osg::PrimitiveSet::TRIANGLES:
      for (size_t i = 0; i + 2 < n; i += 3)
        add(v[i], v[i + 1], v[i + 2], false);
      return true;
    case osg::PrimitiveSet::TRIANGLE_STRIP:
      for (size_t i = 0; i + 2 < n; ++i) {
        if (i % 2)
          add(v[i], v[i + 2], v[i + 1], true);
        else
          add(v[i], v[i + 1], v[i + 2], true);
      }
      return true;
    case osg::PrimitiveSet::TRIANGLE_FAN:
    case osg::PrimitiveSet::POLYGON:
      for (size_t i = 1; i + 1 < n; ++i)
        add(v[0], v[i], v[i + 1], true);
      return true;
    case osg::PrimitiveSet::QUADS:
      for (size_t i = 0; i + 3 < n; i += 4) {
        add(v[i], v[i + 1], v[i + 2], false);
        add(v[i], v[i + 2], v[i + 3], false);
      }
      return true;
    case osg::PrimitiveSet::QUAD_STRIP:
      for (size_t i = 0; i + 3 < n; i += 2) {
        add(v[i], v[i + 1], v[i + 2], true);
        add(v[i + 1], v[i + 3], v[i + 2], true);
      }
      return true;
    default:
      return false;
  }
}

bool finite(const osg::Vec3d& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}

// Calls take(array) with `a` as a FloatArray or a DoubleArray; false when it is neither.
template <class FloatArray, class DoubleArray, class Take>
bool either_array(const osg::Array* a, Take take) {
  if (const auto* f = dynamic_cast<const FloatArray*>(a)) {
    take(*f);
  } else if (const auto* d = dynamic_cast<const DoubleArray*>(a)) {
    take(*d);
  } else {
    return false;
  }
  return true;
}

bool transformed_positions(const osg::Array* a, const osg::Matrixd& m, std::vector<Vec3>& out) {
  return either_array<osg::Vec3Array, osg::Vec3dArray>(a, [&](const auto& array) {
    out.reserve(array.size());
    for (const auto& p : array) {
      const osg::Vec3d q = osg::Vec3d(p) * m;  // row vectors, as OSG multiplies them
      out.push_back({q.x(), q.y(), q.z()});
    }
  });
}

bool texcoords(const osg::Array* a, std::vector<Vec2>& out) {
  return either_array<osg::Vec2Array, osg::Vec2dArray>(a, [&](const auto& array) {
    out.reserve(array.size());
    for (const auto& t : array)
      out.push_back({t.x(), t.y()});
  });
}

}  // namespace

Diagnostics append_geometry(const osg::Geometry& g, const osg::Matrixd& m, int32_t material,
                            const std::string& file, MeshSoup& soup, GeometrySkips& skips) {
  Diagnostics diags;
  std::vector<Vec3> positions;
  if (!transformed_positions(g.getVertexArray(), m, positions)) {
    skips.no_vertices += g.getVertexArray() != nullptr || g.getNumPrimitiveSets() > 0;
    return diags;
  }
  for (size_t i = 0; i < positions.size(); ++i) {
    const Vec3& p = positions[i];
    if (!finite(osg::Vec3d(p[0], p[1], p[2]))) {
      diags.error(file, 0,
                  "vertex " + std::to_string(i) + " of geometry '" + g.getName() +
                      "' has a non-finite coordinate: the file is corrupt (write it again)");
      return diags;
    }
  }
  const size_t base = soup.positions.size();
  const size_t uv_base = soup.texcoords.size();
  if (base + positions.size() > static_cast<size_t>(std::numeric_limits<int32_t>::max()) ||
      uv_base + positions.size() > static_cast<size_t>(std::numeric_limits<int32_t>::max())) {
    diags.error(file, 0, "more than 2^31 vertices in one tile: too large to read");
    return diags;
  }
  std::vector<Vec2> uv;
  if (const osg::Array* t = g.getTexCoordArray(0)) {
    if (!texcoords(t, uv) || uv.size() != positions.size()) {
      ++skips.bad_texcoords;
      uv.clear();
    }
  }
  const bool has_uv = !uv.empty();
  soup.positions.insert(soup.positions.end(), positions.begin(), positions.end());
  soup.texcoords.insert(soup.texcoords.end(), uv.begin(), uv.end());

  std::vector<uint32_t> run;
  std::vector<Corner> tris;
  auto emit = [&](GLenum mode) {
    tris.clear();
    if (!triangulate(mode, run, tris)) {
      ++skips.not_triangles;
      return;
    }
    for (const Corner& c : tris) {
      if (c[0] >= positions.size() || c[1] >= positions.size() || c[2] >= positions.size()) {
        ++skips.out_of_range;
        continue;
      }
      const Tri t{static_cast<int32_t>(base + c[0]), static_cast<int32_t>(base + c[1]),
                  static_cast<int32_t>(base + c[2])};
      const Tri tuv =
          has_uv ? Tri{static_cast<int32_t>(uv_base + c[0]), static_cast<int32_t>(uv_base + c[1]),
                       static_cast<int32_t>(uv_base + c[2])}
                 : Tri{kNone, kNone, kNone};
      soup.add_triangle(t, material, kNone, tuv);
    }
  };
  for (unsigned k = 0; k < g.getNumPrimitiveSets(); ++k) {
    const osg::PrimitiveSet* p = g.getPrimitiveSet(k);
    if (!p) continue;
    if (const auto* lengths = dynamic_cast<const osg::DrawArrayLengths*>(p)) {
      // Runs of consecutive vertices from `first`, one per length.
      int64_t first = lengths->getFirst();
      for (const GLsizei len : *lengths) {
        run.clear();
        for (int64_t i = 0; i < len; ++i) {
          const int64_t index = first + i;
          const bool out = index < 0 || index >= static_cast<int64_t>(positions.size());
          run.push_back(out ? static_cast<uint32_t>(positions.size())
                            : static_cast<uint32_t>(index));
          if (out) break;
        }
        emit(p->getMode());
        first += len;
      }
      continue;
    }
    run_indices(*p, positions.size(), run);
    emit(p->getMode());
  }
  return diags;
}

}  // namespace semanticmesh::io::detail
