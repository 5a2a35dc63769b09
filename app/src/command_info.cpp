// `semanticmesh info FILE`: what a mesh file holds and what is wrong with it.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "semanticmesh/app/cli.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/quality.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/mesh/geometry_checks.hpp"
#include "semanticmesh/pipeline/tileset_description.hpp"
#include "tileset_info.hpp"

namespace semanticmesh::app {
namespace {

struct InfoOptions {
  std::string file;
  pipeline::TilesetArgs tileset;  // when `file` is a tile set: its options
  bool check = false;             // self-intersections and zero-area faces (slower)
  bool json = false;
};

struct GroupCount {
  std::string name;
  std::string semantic;
  int32_t instance;
  size_t faces;
};

std::vector<GroupCount> count_groups(const MeshSoup& soup) {
  std::vector<size_t> faces(soup.groups.size(), 0);
  size_t ungrouped = 0;
  for (int32_t g : soup.face_group)
    (g == kNone ? ungrouped : faces[g])++;
  std::vector<GroupCount> out;
  if (ungrouped > 0) out.push_back({"(no group)", "Unclassified", -1, ungrouped});
  for (size_t i = 0; i < soup.groups.size(); ++i) {
    const SemanticGroup& g = soup.groups[i];
    out.push_back({g.name, std::string(cityjson_name(g.semantic)), g.instance, faces[i]});
  }
  return out;
}

nlohmann::json vec_json(const Vec3& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

// What `info` says of a mesh beyond its arrays' sizes; the --check ones only when asked
// (they are slower).
struct MeshFacts {
  TopologyReport topo;
  Bounds box;
  fusion::QualityStats quality;
  std::vector<GroupCount> groups;
  std::vector<size_t> material_faces;          // per material
  std::optional<SelfIntersectionReport> self;  // --check
  size_t zero_area = 0;                        // --check
};

// Measured once, for either form of the report.
MeshFacts gather_facts(const MeshSoup& soup, bool check) {
  MeshFacts f;
  f.topo = analyze_topology(soup);
  f.box = bounds(soup);
  f.quality = fusion::triangle_quality_stats(soup);
  f.groups = count_groups(soup);
  f.material_faces.assign(soup.materials.size(), 0);
  for (int32_t m : soup.face_material) {
    if (m != kNone) ++f.material_faces[m];
  }
  if (check) {
    f.self = find_self_intersections(soup);
    f.zero_area = count_zero_area_faces(soup);
  }
  return f;
}

// The report as --json prints it.
nlohmann::ordered_json info_json(const InfoOptions& opt, const MeshSoup& soup, const MeshFacts& f,
                                 size_t warnings) {
  nlohmann::ordered_json j;
  j["file"] = opt.file;
  j["format"] = io::format_name(io::format_of(opt.file));
  j["vertices"] = soup.positions.size();
  j["faces"] = soup.triangles.size();
  j["texture_coordinates"] = soup.texcoords.size();
  j["normals"] = soup.normals.size();
  if (soup.frame) {
    j["frame"] = {{"srs", to_string(soup.frame->crs)}, {"origin", vec_json(soup.frame->origin)}};
  }
  if (!f.box.empty) {
    j["bounding_box"] = {{"min", vec_json(f.box.min)},
                         {"max", vec_json(f.box.max)},
                         {"size", vec_json(sub(f.box.max, f.box.min))}};
  }
  auto& jg = j["groups"] = nlohmann::json::array();
  for (const auto& g : f.groups) {
    jg.push_back(
        {{"name", g.name}, {"semantic", g.semantic}, {"instance", g.instance}, {"faces", g.faces}});
  }
  auto& jm = j["materials"] = nlohmann::json::array();
  for (size_t i = 0; i < soup.materials.size(); ++i) {
    const Material& m = soup.materials[i];
    jm.push_back({{"name", m.name}, {"texture", m.texture}, {"faces", f.material_faces[i]}});
  }
  const TopologyReport& topo = f.topo;
  j["topology"] = {{"edges", topo.edges},
                   {"border_edges", topo.border_edges},
                   {"border_loops", topo.border_loops},
                   {"non_manifold_edges", topo.non_manifold_edges},
                   {"non_manifold_vertices", topo.non_manifold_vertices},
                   {"inconsistently_oriented_edges", topo.inconsistent_edges},
                   {"degenerate_faces", topo.degenerate_faces},
                   {"duplicate_faces", topo.duplicate_faces},
                   {"isolated_vertices", topo.isolated_vertices},
                   {"components", topo.components}};
  j["triangle_quality"] = {
      {"mean", f.quality.mean}, {"min", f.quality.min}, {"below_0.1", f.quality.below_0_1}};
  if (f.self) {
    j["checks"] = {{"self_intersecting_pairs", f.self->face_pairs.size()},
                   {"faces_in_self_intersections", f.self->faces_involved},
                   {"zero_area_faces", f.zero_area}};
  }
  j["warnings"] = warnings;
  return j;
}

// The report as text, a "key  value" line each, the groups and materials under their
// counts.
void print_info(const InfoOptions& opt, const MeshSoup& soup, const MeshFacts& f) {
  auto line = [](const char* key, const std::string& value) {
    std::printf("%-24s %s\n", key, value.c_str());
  };
  auto num = [](size_t n) { return std::to_string(n); };
  auto vec = [](const Vec3& v) {
    return format_double(v[0]) + " " + format_double(v[1]) + " " + format_double(v[2]);
  };
  line("file", opt.file);
  line("format", std::string(io::format_name(io::format_of(opt.file))));
  line("vertices", num(soup.positions.size()));
  line("faces", num(soup.triangles.size()));
  line("texture coordinates", num(soup.texcoords.size()));
  line("normals", num(soup.normals.size()));
  if (soup.frame)
    line("frame", to_string(soup.frame->crs) + " origin " + to_string(soup.frame->origin));
  if (!f.box.empty) {
    line("bounding box min", vec(f.box.min));
    line("bounding box max", vec(f.box.max));
    line("bounding box size", vec(sub(f.box.max, f.box.min)));
  }
  line("groups", num(f.groups.size()));
  for (const auto& g : f.groups) {
    std::printf("  %-22s %-20s %zu faces\n", g.name.c_str(), g.semantic.c_str(), g.faces);
  }
  line("materials", num(soup.materials.size()));
  for (size_t i = 0; i < soup.materials.size(); ++i) {
    const Material& m = soup.materials[i];
    std::printf("  %-22s %-20s %zu faces\n", m.name.c_str(),
                m.texture.empty() ? "(no texture)" : m.texture.c_str(), f.material_faces[i]);
  }
  const TopologyReport& topo = f.topo;
  line("edges", num(topo.edges));
  line("border loops", num(topo.border_loops) + " (" + num(topo.border_edges) + " border edges)");
  line("non-manifold edges", num(topo.non_manifold_edges));
  line("non-manifold vertices", num(topo.non_manifold_vertices));
  line("inconsistent edges",
       num(topo.inconsistent_edges) + " (two faces traverse them the same way)");
  line("degenerate faces", num(topo.degenerate_faces) + " (a repeated vertex)");
  line("duplicate faces", num(topo.duplicate_faces));
  line("isolated vertices", num(topo.isolated_vertices));
  line("components", num(topo.components));
  line("triangle quality", "mean " + format_double(std::round(f.quality.mean * 1e4) / 1e4) +
                               ", min " + format_double(std::round(f.quality.min * 1e4) / 1e4) +
                               ", " + num(f.quality.below_0_1) + " below 0.1");
  if (f.self) {
    line("self-intersections", num(f.self->face_pairs.size()) + " face pairs (" +
                                   num(f.self->faces_involved) + " faces)");
    line("zero-area faces", num(f.zero_area));
  } else {
    line("self-intersections", "not checked (use --check)");
  }
}

// Reads the file and reports on it, as text or (--json) as JSON.
int run_info(InfoOptions opt) {
  if (pipeline::tileset_kind(opt.file) != pipeline::TilesetKind::Mesh) {
    opt.tileset.tiles = opt.file;
    return run_tileset_info(opt.tileset, opt.json);
  }
  Result<MeshSoup> read = io::read_mesh(opt.file);
  print_diagnostics(read.diagnostics);
  if (!read) return kExitInputError;
  const MeshFacts facts = gather_facts(*read, opt.check);
  if (opt.json)
    std::cout << info_json(opt, *read, facts, read.diagnostics.warning_count()).dump(2) << '\n';
  else
    print_info(opt, *read, facts);
  return kExitOk;
}

}  // namespace

void add_info_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Describe a mesh file (OBJ, PLY, OFF, OSGB, glb, b3dm): counts, groups, materials, bounding "
      "box, border loops, non-manifold elements; self-intersections with --check. Or "
      "a tile set (ContextCapture folder of OBJ or OSGB tiles, 3D Tiles tileset.json): "
      "format, tiles, levels, frame, extent, and the faces of every tile at the level "
      "`run` would read; exit code 1 when a tile cannot be read.");
  cmd->add_option(
         "FILE", opt->file,
         "mesh file (.obj, .ply, .off, .osgb, .glb, .b3dm), tile set folder or tileset.json")
      ->required();
  cmd->add_flag("--check", opt->check, "also find self-intersections and zero-area faces (slower)");
  cmd->add_flag("--json", opt->json, "print the report as JSON on stdout");
  cmd->add_option("--lod", opt->tileset.lod, "a tile set's level of detail, as `run --lod`");
  cmd->add_option("--geometric-error", opt->tileset.geometric_error,
                  "a 3D Tiles set's geometric error, as `run --geometric-error`");
  cmd->add_option("--srs", opt->tileset.srs, "a 3D Tiles set's working CRS, as `run --srs`");
  cmd->add_option("--origin", opt->tileset.origin, "a 3D Tiles set's origin, as `run --origin`");
  cmd->callback([opt, &exit_code] { exit_code = run_info(*opt); });
}

}  // namespace semanticmesh::app
