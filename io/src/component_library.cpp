#include "semanticmesh/io/component_library.hpp"

#include <cmath>
#include <map>
#include <unordered_set>

#include "file_bytes.hpp"
#include "json_file.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/io/obj.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr std::string_view kFormat = "semanticmesh-components";
constexpr int kVersion = 1;

std::string plural(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Checks shared by the reader and the writer, so whatever is written reads back.
std::string spec_problem(const ComponentSpec& s) {
  if (s.name.empty()) return "has an empty name";
  const double size[3] = {s.width, s.height, s.depth};
  const char* names[3] = {"width", "height", "depth"};
  for (int k = 0; k < 3; ++k) {
    if (!(size[k] > 0) || !std::isfinite(size[k])) {
      std::string m = names[k];
      m += " must be a positive number of metres";
      return m;
    }
  }
  const fs::path mesh(s.mesh_file);
  if (s.mesh_file.empty()) return "has no mesh file";
  if (mesh.is_absolute()) return "mesh '" + s.mesh_file + "' must be relative to the folder";
  for (const fs::path& part : mesh) {
    if (part == "..") return "mesh '" + s.mesh_file + "' must stay inside the folder (no '..')";
  }
  return {};
}

std::string mesh_problem(const MeshSoup& mesh) {
  const TopologyReport t = analyze_topology(mesh);
  std::string m;
  if (t.border_loops != 1) {
    m = "must have exactly one boundary loop (the rim that meets the facade), it has ";
    m += std::to_string(t.border_loops);
  }
  if (t.non_manifold_edges > 0 || t.non_manifold_vertices > 0) {
    if (!m.empty()) m += "; ";
    m += "must be manifold, it has " +
         plural(t.non_manifold_edges, "non-manifold edge", "non-manifold edges");
    m += " and " + plural(t.non_manifold_vertices, "non-manifold vertex", "non-manifold vertices");
  }
  return m;
}

// One manifest entry; empty `problem` when usable.
ComponentSpec spec_of(const json& c, std::string& problem) {
  ComponentSpec spec;
  if (!c.is_object()) {
    problem = "is " + detail::describe(c) + ", expected an object";
    return spec;
  }
  const json name = c.value("name", json());
  const json semantic = c.value("semantic", json());
  const json size = c.value("size", json());
  const json mesh = c.value("mesh", json());
  if (!name.is_string()) {
    problem = "has no \"name\" string";
    return spec;
  }
  spec.name = name.get<std::string>();
  if (!semantic.is_string()) {
    problem = "has no \"semantic\" string (a class such as \"Window\")";
    return spec;
  }
  const std::optional<SemanticClass> cls = parse_semantic_class(semantic.get<std::string>());
  if (!cls) {
    problem = "has unknown semantic class '" + semantic.get<std::string>() + "' (expected ";
    for (int k = 0; k < kSemanticClassCount; ++k) {
      problem += k == 0 ? "" : ", ";
      problem += cityjson_name(static_cast<SemanticClass>(k));
    }
    problem += ")";
    return spec;
  }
  spec.semantic = *cls;
  Vec3 wh_d{};
  std::string why;
  if (!detail::get_vec3(size, wh_d, why)) {
    problem = "size [width, height, depth]: " + why;
    return spec;
  }
  spec.width = wh_d[0];
  spec.height = wh_d[1];
  spec.depth = wh_d[2];
  if (!mesh.is_string()) {
    problem = "has no \"mesh\" string (the OBJ file, relative to the folder)";
    return spec;
  }
  spec.mesh_file = mesh.get<std::string>();
  problem = spec_problem(spec);
  return spec;
}

}  // namespace

Result<std::vector<Component>> read_component_library(const fs::path& dir) {
  const fs::path manifest = dir / "manifest.json";
  const std::string file = manifest.string();
  std::error_code ec;
  if (!fs::exists(manifest, ec)) {
    return make_error<std::vector<Component>>(
        file, 0, "not found: not a component library folder (it needs a manifest.json)");
  }
  Result<json> doc = detail::read_json_file(manifest);
  if (!doc) return {std::nullopt, std::move(doc.diagnostics)};
  const json& root = *doc;
  if (!root.is_object() || root.value("format", json()) != kFormat) {
    std::string m = "not a component manifest: expected \"format\": \"";
    m += kFormat;
    m += "\"";
    return make_error<std::vector<Component>>(file, 0, std::move(m));
  }
  if (root.value("version", json()) != kVersion) {
    std::string m = "manifest version ";
    m += root.value("version", json()).dump();
    m += " is not supported (this build reads version " + std::to_string(kVersion) + ")";
    return make_error<std::vector<Component>>(file, 0, std::move(m));
  }
  const json components = root.value("components", json());
  if (!components.is_array()) {
    return make_error<std::vector<Component>>(file, 0, "no \"components\" array");
  }

  Diagnostics diags;
  std::vector<Component> out;
  std::unordered_set<std::string> names;
  for (size_t i = 0; i < components.size(); ++i) {
    std::string problem;
    Component c;
    c.spec = spec_of(components[i], problem);
    std::string label = "component ";
    label +=
        c.spec.name.empty() ? "components[" + std::to_string(i) + "]" : "'" + c.spec.name + "'";
    const bool fresh = c.spec.name.empty() || names.insert(c.spec.name).second;
    if (problem.empty() && !fresh) problem = "is there twice (names are unique)";
    const fs::path mesh_path = dir / c.spec.mesh_file;
    if (problem.empty() && !fs::is_regular_file(mesh_path, ec)) {
      problem = "mesh '" + c.spec.mesh_file + "' not found (looked for " + mesh_path.string() + ")";
    }
    if (problem.empty()) {
      Result<MeshSoup> mesh = read_obj(mesh_path);
      // The mesh's errors only cost this component: warnings, like its skip below.
      for (Diagnostic d : mesh.diagnostics) {
        d.severity = Severity::Warning;
        diags.add(std::move(d));
      }
      if (!mesh) {
        problem = "mesh '" + c.spec.mesh_file + "' cannot be read (see the errors above)";
      } else if (std::string why = mesh_problem(*mesh); !why.empty()) {
        problem = "mesh '" + c.spec.mesh_file + "' " + why;
      } else {
        c.mesh = std::move(*mesh);
      }
    }
    if (!problem.empty()) {
      diags.warning(file, 0, label + " " + problem + "; left out");
      continue;
    }
    out.push_back(std::move(c));
  }
  if (out.empty() && !components.empty()) {
    diags.error(file, 0, "no component of the library is usable (see the warnings above)");
    return {std::nullopt, std::move(diags)};
  }
  return make_result(std::move(out), std::move(diags));
}

Diagnostics write_component_library(const fs::path& dir, const std::vector<Component>& components) {
  const fs::path manifest = dir / "manifest.json";
  const std::string file = manifest.string();
  Diagnostics diags;
  std::unordered_set<std::string_view> names;
  std::map<std::string, const MeshSoup*> meshes;  // by file; sorted: written in a fixed order
  for (const Component& c : components) {
    std::string problem = spec_problem(c.spec);
    const bool fresh = c.spec.name.empty() || names.insert(c.spec.name).second;
    if (problem.empty() && !fresh) problem = "is there twice (names are unique)";
    if (problem.empty()) {
      if (std::string why = mesh_problem(c.mesh); !why.empty()) problem = "mesh " + why;
    }
    if (problem.empty()) {
      const auto [it, first_use] = meshes.emplace(c.spec.mesh_file, &c.mesh);
      if (!first_use && !(*it->second == c.mesh)) {
        problem =
            "shares mesh file '" + c.spec.mesh_file + "' with another component but not its mesh";
      }
    }
    if (!problem.empty()) {
      diags.error(file, 0, "component '" + c.spec.name + "' " + problem + "; nothing was written");
    }
  }
  if (diags.has_errors()) return diags;

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    diags.error(dir.string(), 0, "cannot create the library folder: " + ec.message());
    return diags;
  }
  for (const auto& [mesh_file, mesh] : meshes) {
    const fs::path path = dir / mesh_file;
    fs::create_directories(path.parent_path(), ec);
    diags.append(write_obj(*mesh, path));
    if (diags.has_errors()) return diags;
  }

  ordered_json root = ordered_json::object();
  root["format"] = kFormat;
  root["version"] = kVersion;
  root["frame"] = ordered_json::object();
  root["frame"]["origin"] = "rim centre";
  root["frame"]["x"] = "width, to the right seen from outside";
  root["frame"]["y"] = "up";
  root["frame"]["z"] = "outward, the rim lies in z = 0";
  root["components"] = ordered_json::array();
  for (const Component& c : components) {
    ordered_json entry = ordered_json::object();
    entry["name"] = c.spec.name;
    entry["semantic"] = cityjson_name(c.spec.semantic);
    entry["size"] = ordered_json::array({c.spec.width, c.spec.height, c.spec.depth});
    entry["mesh"] = c.spec.mesh_file;
    root["components"].push_back(std::move(entry));
  }
  diags.append(detail::write_file_atomically(manifest, detail::dump_json(root, 2) + "\n"));
  return diags;
}

}  // namespace semanticmesh::io
