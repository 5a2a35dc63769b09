#pragma once
// A component library on disk (core/component.hpp): a folder with manifest.json and one
// OBJ per component mesh.
//
//   {
//     "format": "semanticmesh-components",
//     "version": 1,
//     "frame": {"origin": "rim centre", "x": "width, to the right seen from outside",
//               "y": "up", "z": "outward, the rim lies in z = 0"},
//     "components": [
//       {"name": "window", "semantic": "Window", "size": [1.2, 1.5, 0.2],
//        "mesh": "window.obj"},
//       ...
//     ]
//   }
//
// name: unique, what placements call it. semantic: a CityJSON class name (written;
// short names such as "window" are accepted on read). size: [width, height, depth] in
// metres, each > 0. mesh: an OBJ path relative to the folder (subfolders allowed, no
// ".."). "frame" documents the component frame for people; it is written, not read.
// Every mesh must be an open surface whose only border is the rim: exactly one boundary
// loop, no non-manifold edges or vertices.
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <filesystem>
#include <vector>

#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io {

// Errors, no value: no manifest, JSON syntax (with its line), wrong format or version, no
// components array, or not one usable component. A component with a problem - unknown
// semantic class, non-positive size, duplicate name, missing mesh file, a mesh that
// cannot be read (its own messages name the OBJ and line, as warnings) or has other than
// one boundary loop or is non-manifold - is left out with a warning naming the manifest
// and the component: placements that name it are then rejected as unknown components,
// and the rest of a job goes on. Every problem is reported, not only the first.
Result<std::vector<Component>> read_component_library(const std::filesystem::path& dir);

// Creates `dir` if needed, writes the OBJs (io::write_obj, with .mtl where they have
// materials), then manifest.json last, so a manifest means a complete library. Refuses
// (errors, nothing written) what the reader would reject; components sharing a mesh
// file must have equal meshes, which is written once.
Diagnostics write_component_library(const std::filesystem::path& dir,
                                    const std::vector<Component>& components);

}  // namespace semanticmesh::io
