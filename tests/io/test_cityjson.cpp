// CityJSON writer (issue 25, first step): the checks cjval makes beyond the schema -
// vertex indices in range, semantics shaped like the boundaries, parent/children both
// ways, no duplicate vertices after the transform - and coordinates back within the scale.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "gltf_validator.hpp"
#include "semanticmesh/io/cityjson.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

using json = nlohmann::json;

// A wall (two faces), a roof, the ground, a window and a door in the wall, a balcony, an
// unclassified face and one too small to keep at a millimetre; far from the origin.
MeshSoup building() {
  MeshSoup s;
  s.positions = {{0, 0, 0},    {4, 0, 0},      {4, 0, 3},      {0, 0, 3},     // wall 0-3
                 {0, 0, 3},    {4, 0, 3},      {2, 2, 4},                     // roof 4-6
                 {0, 0, 0},    {4, 0, 0},      {2, 2, 0},                     // ground 7-9
                 {1, -0.1, 1}, {2, -0.1, 1},   {2, -0.1, 2},   {1, -0.1, 2},  // window 10-13
                 {3, -0.1, 0}, {3.8, -0.1, 0}, {3.8, -0.1, 2},                // door 14-16
                 {0.5, -1, 2}, {1.5, -1, 2},   {1.5, 0, 2},                   // balcony 17-19
                 {5, 5, 5},    {6, 5, 5},      {5, 6, 5},                     // unclassified 20-22
                 {1, 1, 1},    {1.0001, 1, 1}, {1, 1.0001, 1}};               // collapses 23-25
  auto group = [&](const std::string& name) { return s.group_index(name); };
  const int32_t wall = group("wall"), roof = group("roof"), ground = group("ground");
  const int32_t window = group("window_0001"), door = group("door_0001");
  const int32_t balcony = group("balcony_0001");
  for (SemanticGroup& g : s.groups)
    g = parse_group_name(g.name);
  s.add_triangle({0, 1, 2}, kNone, wall);
  s.add_triangle({0, 2, 3}, kNone, wall);
  s.add_triangle({4, 5, 6}, kNone, roof);
  s.add_triangle({7, 9, 8}, kNone, ground);
  s.add_triangle({10, 11, 12}, kNone, window);
  s.add_triangle({10, 12, 13}, kNone, window);
  s.add_triangle({14, 15, 16}, kNone, door);
  s.add_triangle({17, 18, 19}, kNone, balcony);
  s.add_triangle({17, 19, 18}, kNone, balcony);
  s.add_triangle({20, 21, 22});
  s.add_triangle({23, 24, 25}, kNone, wall);
  return s;
}

CityJsonOptions options() {
  CityJsonOptions o;
  o.building_id = "b0042";
  o.reference_system = "https://www.opengis.net/def/crs/EPSG/0/32650";
  o.origin = {512345.6789, 3456789.0123, 21.5};
  o.component_of_group = {
      {"window_0001", "window"}, {"door_0001", "door"}, {"balcony_0001", "balcony"}};
  return o;
}

TEST(CityJson, OneBuildingWithItsOpeningsInItsWallAndItsBalconyAsAnInstallation) {
  const MeshSoup soup = building();
  const Result<std::string> text = cityjson_text(soup, options());
  ASSERT_TRUE(text.ok());
  ASSERT_EQ(text.diagnostics.warning_count(), 1u);  // the collapsed face, said
  const json doc = json::parse(*text);
  EXPECT_EQ(doc["type"], "CityJSON");
  EXPECT_EQ(doc["version"], "2.0");
  EXPECT_EQ(doc["metadata"]["referenceSystem"], options().reference_system);
  const json& objects = doc["CityObjects"];
  ASSERT_EQ(objects.size(), 2u);
  const json& b = objects["b0042"];
  EXPECT_EQ(b["type"], "Building");
  EXPECT_EQ(b["children"], json::array({"b0042-balcony_0001"}));
  const json& balcony = objects["b0042-balcony_0001"];
  EXPECT_EQ(balcony["type"], "BuildingInstallation");
  EXPECT_EQ(balcony["parents"], json::array({"b0042"}));
  EXPECT_EQ(balcony["attributes"]["component"], "balcony");
  ASSERT_EQ(balcony["geometry"][0]["boundaries"].size(), 2u);

  const json& g = b["geometry"][0];
  EXPECT_EQ(g["type"], "MultiSurface");
  EXPECT_EQ(g["lod"], "3");
  // 11 faces: 2 on the balcony, 1 collapsed -> 8 surfaces, semantics shaped alike.
  ASSERT_EQ(g["boundaries"].size(), 8u);
  ASSERT_EQ(g["semantics"]["values"].size(), g["boundaries"].size());
  const json& surfaces = g["semantics"]["surfaces"];
  std::map<std::string, int> of_type;
  for (size_t s = 0; s < surfaces.size(); ++s)
    of_type[surfaces[s]["type"]] = static_cast<int>(s);
  ASSERT_EQ(surfaces.size(), 5u);
  for (const char* t : {"WallSurface", "RoofSurface", "GroundSurface", "Window", "Door"})
    ASSERT_TRUE(of_type.count(t)) << t;
  const int wall = of_type["WallSurface"];
  EXPECT_EQ(surfaces[of_type["Window"]]["parent"], wall);
  EXPECT_EQ(surfaces[of_type["Door"]]["parent"], wall);
  EXPECT_EQ(surfaces[of_type["Window"]]["component"], "window");
  EXPECT_EQ(surfaces[of_type["Window"]]["component_id"], "window_0001");
  std::set<int> children;
  for (const json& c : surfaces[wall]["children"])
    children.insert(c.get<int>());
  EXPECT_EQ(children, (std::set<int>{of_type["Window"], of_type["Door"]}));
  std::map<int, int> faces_of_surface;
  size_t unclassified = 0;
  for (const json& v : g["semantics"]["values"]) {
    if (v.is_null()) {
      ++unclassified;
    } else {
      ASSERT_LT(v.get<size_t>(), surfaces.size());
      ++faces_of_surface[v.get<int>()];
    }
  }
  EXPECT_EQ(unclassified, 1u);
  EXPECT_EQ(faces_of_surface[wall], 2);
  EXPECT_EQ(faces_of_surface[of_type["Window"]], 2);

  // Vertices: integers, distinct, every index in range, back within half a step.
  const json& vertices = doc["vertices"];
  std::set<std::array<int64_t, 3>> distinct;
  for (const json& v : vertices)
    distinct.insert({v[0].get<int64_t>(), v[1].get<int64_t>(), v[2].get<int64_t>()});
  EXPECT_EQ(distinct.size(), vertices.size());
  const double scale = doc["transform"]["scale"][0];
  EXPECT_EQ(scale, 0.001);
  std::vector<std::array<double, 3>> back;
  for (const json& v : vertices) {
    std::array<double, 3> p{};
    for (int k = 0; k < 3; ++k)
      p[k] = v[k].get<double>() * scale + doc["transform"]["translate"][k].get<double>();
    back.push_back(p);
  }
  for (const json* geometry : {&g, &balcony["geometry"][0]}) {
    for (const json& surface : (*geometry)["boundaries"]) {
      ASSERT_EQ(surface.size(), 1u);  // one ring
      std::set<int> ring;
      for (const json& i : surface[0]) {
        ASSERT_LT(i.get<size_t>(), vertices.size());
        ring.insert(i.get<int>());
      }
      EXPECT_EQ(ring.size(), 3u);
    }
  }
  // The roof's apex, (2, 2, 4) in the soup: at the origin's offset, within half a step.
  bool apex = false;
  for (const auto& p : back) {
    apex = apex || (std::abs(p[0] - (options().origin[0] + 2)) <= 0.0005 + 1e-9 &&
                    std::abs(p[1] - (options().origin[1] + 2)) <= 0.0005 + 1e-9 &&
                    std::abs(p[2] - (options().origin[2] + 4)) <= 0.0005 + 1e-9);
  }
  EXPECT_TRUE(apex);
}

TEST(CityJson, ReferenceSystemsAsUrls) {
  EXPECT_EQ(cityjson_reference_system("EPSG:32650"),
            "https://www.opengis.net/def/crs/EPSG/0/32650");
  EXPECT_EQ(cityjson_reference_system("EPSG:28992+5709"),
            "https://www.opengis.net/def/crs-compound?1=https://www.opengis.net/def/crs/EPSG/0/"
            "28992&2=https://www.opengis.net/def/crs/EPSG/0/5709");
  for (const char* none : {"", "EPSG:", "EPSG:x", "EPSG:012", "EPSG:1+", "EPSG:+5",
                           "ENU:31.2,117.1", "PROJCS[\"x\"]", "EPSG:32650+5773+1"})
    EXPECT_FALSE(cityjson_reference_system(none)) << none;
}

TEST(CityJson, RefusesWhatItCannotWrite) {
  CityJsonOptions o = options();
  o.building_id = "";
  EXPECT_FALSE(cityjson_text(building(), o).ok());
  o = options();
  o.scale = 0;
  EXPECT_FALSE(cityjson_text(building(), o).ok());
  MeshSoup tiny;
  tiny.positions = {{0, 0, 0}, {0.0001, 0, 0}, {0, 0.0001, 0}};
  tiny.add_triangle({0, 1, 2});
  EXPECT_FALSE(cityjson_text(tiny, options()).ok());
  MeshSoup nan = building();
  nan.positions[0][0] = std::nan("");
  EXPECT_FALSE(cityjson_text(nan, options()).ok());
  testing::TempDir dir;
  EXPECT_TRUE(write_cityjson(tiny, dir / "b.city.json", options()).has_errors());
  EXPECT_FALSE(std::filesystem::exists(dir / "b.city.json"));
  EXPECT_FALSE(write_cityjson(building(), dir / "b.city.json", options()).has_errors());
  EXPECT_TRUE(std::filesystem::exists(dir / "b.city.json"));
}

// The official CityJSON 2.0.2 schemas accept it (skipped where they are not beside the
// repository, as in a clean clone: ../shared/cityjson-2.0.2).
TEST(CityJson, TheOfficialSchemasAcceptIt) {
  testing::TempDir dir;
  ASSERT_FALSE(write_cityjson(building(), dir / "b.city.json", options()).has_errors());
  const CityJsonSchemaCheck c = check_cityjson_schema(dir / "b.city.json");
  if (c.absent) GTEST_SKIP() << "no CityJSON 2.0.2 schemas beside the repository";
  EXPECT_TRUE(c.result);
  // ... and would say so of a broken one.
  std::string text = testing::read_text(dir / "b.city.json");
  const size_t at = text.find("\"MultiSurface\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "\"MultiSurfaze\"");
  testing::write_text(dir / "broken.city.json", text);
  EXPECT_FALSE(check_cityjson_schema(dir / "broken.city.json").result);
}

}  // namespace
}  // namespace semanticmesh::io
