#include <gtest/gtest.h>

#include "io_test_helpers.hpp"
#include "semanticmesh/io/component_library.hpp"
#include "semanticmesh/io/obj.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using testing::each_is;
using testing::has_error;
using testing::has_warning;
using testing::read_text;
using testing::TempDir;
using testing::write_text;

// A flat w x h rim-only component centred on the origin, in the z = 0 plane.
Component flat(const std::string& name, SemanticClass semantic, double w, double h,
               const std::string& mesh_file) {
  Component c;
  c.spec = {name, semantic, w, h, 0.1, mesh_file};
  c.mesh = testing::grid_soup(2, 3);
  for (Vec3& p : c.mesh.positions)
    p = {p[0] / 2 * w - w / 2, p[1] / 3 * h - h / 2, 0};
  return c;
}

std::vector<Component> library() {
  return {flat("window", SemanticClass::Window, 1.2, 1.5, "window.obj"),
          flat("door", SemanticClass::Door, 0.9, 2.1, "doors/door.obj"),
          flat("balcony", SemanticClass::BuildingInstallation, 0.1 + 0.2, 1, "balcony.obj")};
}

TEST(ComponentLibrary, RoundTrip) {
  TempDir dir;
  const std::vector<Component> lib = library();
  const Diagnostics w = write_component_library(dir / "lib", lib);
  ASSERT_TRUE(w.empty()) << format(w.items().at(0));
  EXPECT_EQ(read_text(dir / "lib" / "manifest.json"),
            R"({
  "format": "semanticmesh-components",
  "version": 1,
  "frame": {
    "origin": "rim centre",
    "x": "width, to the right seen from outside",
    "y": "up",
    "z": "outward, the rim lies in z = 0"
  },
  "components": [
    {
      "name": "window",
      "semantic": "Window",
      "size": [
        1.2,
        1.5,
        0.1
      ],
      "mesh": "window.obj"
    },
    {
      "name": "door",
      "semantic": "Door",
      "size": [
        0.9,
        2.1,
        0.1
      ],
      "mesh": "doors/door.obj"
    },
    {
      "name": "balcony",
      "semantic": "BuildingInstallation",
      "size": [
        0.30000000000000004,
        1.0,
        0.1
      ],
      "mesh": "balcony.obj"
    }
  ]
}
)");
  EXPECT_TRUE(fs::exists(dir / "lib" / "doors" / "door.obj"));
  const Result<std::vector<Component>> back = read_component_library(dir / "lib");
  ASSERT_TRUE(back.ok()) << format(back.diagnostics.items().at(0));
  EXPECT_TRUE(back.diagnostics.empty());
  ASSERT_EQ(back->size(), lib.size());
  for (size_t i = 0; i < lib.size(); ++i) {
    EXPECT_EQ((*back)[i].spec.name, lib[i].spec.name);
    EXPECT_EQ((*back)[i].spec.semantic, lib[i].spec.semantic);
    EXPECT_EQ((*back)[i].spec.width, lib[i].spec.width);
    EXPECT_EQ((*back)[i].spec.height, lib[i].spec.height);
    EXPECT_EQ((*back)[i].spec.depth, lib[i].spec.depth);
    EXPECT_EQ((*back)[i].spec.mesh_file, lib[i].spec.mesh_file);
    EXPECT_EQ((*back)[i].mesh, lib[i].mesh);
  }
}

// A broken component costs only itself: the rest of the library is read.
TEST(ComponentLibrary, EveryManifestProblemIsReportedAndOnlyBrokenComponentsAreLeftOut) {
  TempDir dir;
  ASSERT_TRUE(write_obj(testing::grid_soup(1, 1), dir / "ok.obj").empty());
  ASSERT_TRUE(write_obj(testing::tetrahedron_soup(), dir / "tetra.obj").empty());
  ASSERT_TRUE(write_obj(testing::non_manifold_edge_soup(), dir / "fin.obj").empty());
  write_text(dir / "manifest.json", R"({"format": "semanticmesh-components", "version": 1,
 "components": [
  {"name": "a", "semantic": "window", "size": [1, 1, 0.1], "mesh": "ok.obj"},
  {"name": "b", "semantic": "Windo", "size": [1, 1, 0.1], "mesh": "ok.obj"},
  {"name": "c", "semantic": "Door", "size": [1, 0, 0.1], "mesh": "ok.obj"},
  {"name": "d", "semantic": "Door", "size": [1, 1, 0.1], "mesh": "missing.obj"},
  {"name": "a", "semantic": "Door", "size": [1, 1, 0.1], "mesh": "ok.obj"},
  {"name": "e", "semantic": "Door", "size": [1, 1, 0.1], "mesh": "tetra.obj"},
  {"name": "f", "semantic": "Door", "size": [1, 1, 0.1], "mesh": "fin.obj"},
  {"name": "g", "semantic": "Door", "size": [1, 1], "mesh": "ok.obj"},
  {"semantic": "Door", "size": [1, 1, 1], "mesh": "ok.obj"},
  {"name": "h", "semantic": "Door", "size": [1, 1, 1], "mesh": "../ok.obj"}
 ]})");
  const Result<std::vector<Component>> r = read_component_library(dir.path());
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 1u);
  EXPECT_EQ(r->front().spec.name, "a");
  EXPECT_EQ(r->front().spec.semantic, SemanticClass::Window);
  // Line 0: an entry is named by its name or index, not its line in manifest.json.
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Warning, (dir / "manifest.json").string(), 0));
  EXPECT_EQ(
      messages(r.diagnostics),
      (std::vector<std::string>{
          "component 'b' has unknown semantic class 'Windo' (expected WallSurface, RoofSurface, "
          "GroundSurface, Window, Door, BuildingInstallation, Unclassified); left out",
          "component 'c' height must be a positive number of metres; left out",
          "component 'd' mesh 'missing.obj' not found (looked for " +
              (dir / "missing.obj").string() + "); left out",
          "component 'a' is there twice (names are unique); left out",
          "component 'e' mesh 'tetra.obj' must have exactly one boundary loop (the rim that meets "
          "the facade), it has 0; left out",
          "component 'f' mesh 'fin.obj' must have exactly one boundary loop (the rim that meets "
          "the facade), it has 2; must be manifold, it has 1 non-manifold edge and 2 "
          "non-manifold vertices; left out",
          "component 'g' size [width, height, depth]: expected an array of 3 numbers, got an "
          "array of 2 values; left out",
          "component components[8] has no \"name\" string; left out",
          "component 'h' mesh '../ok.obj' must stay inside the folder (no '..'); left out",
      }));
}

TEST(ComponentLibrary, NoUsableComponentIsAnError) {
  TempDir dir;
  ASSERT_TRUE(write_obj(testing::tetrahedron_soup(), dir / "tetra.obj").empty());
  write_text(dir / "manifest.json", R"({"format": "semanticmesh-components", "version": 1,
 "components": [{"name": "e", "semantic": "Door", "size": [1, 1, 0.1], "mesh": "tetra.obj"}]})");
  const Result<std::vector<Component>> r = read_component_library(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(messages(r.diagnostics).back(),
            "no component of the library is usable (see the warnings above)");
  const std::string manifest = (dir / "manifest.json").string();
  EXPECT_EQ(r.diagnostics.error_count(), 1u);
  EXPECT_TRUE(has_error(r.diagnostics, manifest, 0, "no component of the library is usable"));
  EXPECT_TRUE(has_warning(r.diagnostics, manifest, 0,
                          "component 'e' mesh 'tetra.obj' must have exactly one boundary loop"));
}

TEST(ComponentLibrary, FileLevelErrors) {
  TempDir dir;
  const std::string manifest = (dir / "manifest.json").string();
  Result<std::vector<Component>> r = read_component_library(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, manifest, 0));
  EXPECT_EQ(messages(r.diagnostics),
            std::vector<std::string>{
                "not found: not a component library folder (it needs a manifest.json)"});
  write_text(dir / "manifest.json", "{\"format\": \"other\"}");
  r = read_component_library(dir.path());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, manifest, 0));
  EXPECT_EQ(messages(r.diagnostics),
            std::vector<std::string>{
                "not a component manifest: expected \"format\": \"semanticmesh-components\""});
  write_text(dir / "manifest.json", "{\"format\": \"semanticmesh-components\", \"version\": 2}");
  r = read_component_library(dir.path());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, manifest, 0));
  EXPECT_EQ(
      messages(r.diagnostics),
      std::vector<std::string>{"manifest version 2 is not supported (this build reads version 1)"});
  write_text(dir / "manifest.json",
             "{\"format\": \"semanticmesh-components\",\n \"version\": 1\n \"components\": []}");
  r = read_component_library(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items().at(0).line, 3);
  EXPECT_TRUE(has_error(r.diagnostics, manifest, 3, "JSON syntax error:"));
}

TEST(ComponentLibrary, WriteRefusesWhatReadRejects) {
  TempDir dir;
  std::vector<Component> lib = library();
  lib[1].mesh = testing::tetrahedron_soup();
  lib[2].spec.width = -1;
  Component shared = flat("window2", SemanticClass::Window, 1, 1, "window.obj");
  lib.push_back(shared);
  const Diagnostics d = write_component_library(dir / "lib", lib);
  EXPECT_TRUE(each_is(d, Severity::Error, (dir / "lib/manifest.json").string(), 0));
  EXPECT_EQ(messages(d),
            (std::vector<std::string>{
                "component 'door' mesh must have exactly one boundary loop (the rim that meets "
                "the facade), it has 0; nothing was written",
                "component 'balcony' width must be a positive number of metres; nothing was "
                "written",
                "component 'window2' shares mesh file 'window.obj' with another component but "
                "not its mesh; nothing was written",
            }));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace semanticmesh::io
