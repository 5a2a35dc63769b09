#pragma once
// One osg::Geometry appended to a MeshSoup (internal to io, for osgb.cpp).

#include <cstddef>
#include <cstdint>
#include <osg/Geometry>
#include <osg/Matrixd>
#include <string>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io::detail {

// What was left out, counted over a file, reported once by the caller.
struct GeometrySkips {
  size_t out_of_range = 0;   // triangles with an index past the vertex array
  size_t not_triangles = 0;  // primitive sets of points or lines (or unknown modes)
  size_t no_vertices = 0;    // geometries whose vertex array is not Vec3 / Vec3d
  size_t bad_texcoords = 0;  // geometries whose unit-0 texture coordinates do not match
};

// Appends the vertices of `g` (through `m`, row vectors as OSG multiplies them), its
// unit-0 texture coordinates and the triangles of its primitive sets, each with
// `material`. Errors on `file`: a non-finite position (nothing is appended then), more
// than 2^31 vertices.
Diagnostics append_geometry(const osg::Geometry& g, const osg::Matrixd& m, int32_t material,
                            const std::string& file, MeshSoup& soup, GeometrySkips& skips);

}  // namespace semanticmesh::io::detail
