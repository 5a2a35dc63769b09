#include "semanticmesh/io/cityjson.hpp"

#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "file_bytes.hpp"

namespace semanticmesh::io {

namespace {

using ordered_json = nlohmann::ordered_json;

// One CityObject's MultiSurface being filled: boundaries and, per surface, its semantic
// object (an index into `surfaces`, or null).
struct SurfaceSet {
  ordered_json boundaries = ordered_json::array();
  ordered_json values = ordered_json::array();
  ordered_json surfaces = ordered_json::array();
  std::map<int32_t, int> surface_of_group;  // soup group -> index into surfaces

  ordered_json geometry(bool with_semantics) const {
    ordered_json g = {{"type", "MultiSurface"}, {"lod", "3"}, {"boundaries", boundaries}};
    if (with_semantics && !surfaces.empty())
      g["semantics"] = {{"surfaces", surfaces}, {"values", values}};
    return g;
  }
};

bool is_opening(SemanticClass c) {
  return c == SemanticClass::Window || c == SemanticClass::Door;
}

// The digits of `s` as a positive EPSG code, or nothing.
std::optional<std::string> epsg_code(std::string_view s) {
  if (s.empty() || s.size() > 9 || s.front() == '0') return std::nullopt;
  for (char c : s)
    if (c < '0' || c > '9') return std::nullopt;
  return std::string(s);
}

}  // namespace

std::optional<std::string> cityjson_reference_system(std::string_view crs) {
  constexpr std::string_view kPrefix = "EPSG:";
  if (crs.size() <= kPrefix.size() || crs.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  const std::string_view codes = crs.substr(kPrefix.size());
  const std::string url = "https://www.opengis.net/def/crs/EPSG/0/";
  const size_t plus = codes.find('+');
  if (plus == std::string_view::npos) {
    const auto code = epsg_code(codes);
    return code ? std::optional<std::string>(url + *code) : std::nullopt;
  }
  const auto horizontal = epsg_code(codes.substr(0, plus));
  const auto vertical = epsg_code(codes.substr(plus + 1));
  if (!horizontal || !vertical) return std::nullopt;
  return "https://www.opengis.net/def/crs-compound?1=" + url + *horizontal + "&2=" + url +
         *vertical;
}

Result<std::string> cityjson_text(const MeshSoup& soup, const CityJsonOptions& o) {
  if (o.building_id.empty())
    return make_error<std::string>("", 0, "a CityJSON building needs an id");
  if (!(o.scale > 0) || !std::isfinite(o.scale))
    return make_error<std::string>("", 0, "the CityJSON transform's scale must be above 0");
  // translate: the box's low corner on the scale's grid, so every coordinate is an exact
  // integer number of steps from it.
  std::array<double, 3> low{std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity()};
  for (const Tri& t : soup.triangles) {
    for (int32_t v : t) {
      for (int k = 0; k < 3; ++k) {
        const double c = soup.positions[v][k] + o.origin[k];
        if (!std::isfinite(c))
          return make_error<std::string>(
              "", 0, "building " + o.building_id + ": a position is not finite");
        low[k] = std::min(low[k], c);
      }
    }
  }
  if (soup.triangles.empty())
    return make_error<std::string>("", 0, "building " + o.building_id + " has no faces");
  for (double& c : low)
    c = std::floor(c / o.scale) * o.scale;

  std::map<std::array<int64_t, 3>, int> vertex_of;
  ordered_json vertices = ordered_json::array();
  auto vertex = [&](int32_t v) {
    std::array<int64_t, 3> q{};
    for (int k = 0; k < 3; ++k)
      q[k] = std::llround((soup.positions[v][k] + o.origin[k] - low[k]) / o.scale);
    const auto [it, added] = vertex_of.try_emplace(q, static_cast<int>(vertex_of.size()));
    if (added) vertices.push_back({q[0], q[1], q[2]});
    return it->second;
  };

  SurfaceSet building;
  std::map<int32_t, SurfaceSet> installations;  // soup group -> its BuildingInstallation
  size_t collapsed = 0;
  for (size_t f = 0; f < soup.face_count(); ++f) {
    const Tri& t = soup.triangles[f];
    const int a = vertex(t[0]), b = vertex(t[1]), c = vertex(t[2]);
    if (a == b || b == c || a == c) {
      ++collapsed;
      continue;
    }
    const int32_t g = f < soup.face_group.size() ? soup.face_group[f] : kNone;
    const SemanticGroup* group = g == kNone ? nullptr : &soup.groups[g];
    SurfaceSet& set = group && group->semantic == SemanticClass::BuildingInstallation
                          ? installations[g]
                          : building;
    set.boundaries.push_back(ordered_json::array({ordered_json::array({a, b, c})}));
    if (!group || group->semantic == SemanticClass::Unclassified ||
        group->semantic == SemanticClass::BuildingInstallation) {
      set.values.push_back(nullptr);
      continue;
    }
    auto [it, added] = set.surface_of_group.try_emplace(g, static_cast<int>(set.surfaces.size()));
    if (added) {
      ordered_json s = {{"type", std::string(cityjson_name(group->semantic))}};
      if (is_opening(group->semantic)) {
        s["component_id"] = group->name;
        const auto component = o.component_of_group.find(group->name);
        if (component != o.component_of_group.end()) s["component"] = component->second;
      }
      set.surfaces.push_back(std::move(s));
    }
    set.values.push_back(it->second);
  }
  if (building.boundaries.empty() && installations.empty())
    return make_error<std::string>("", 0,
                                   "building " + o.building_id +
                                       ": no face keeps three distinct vertices at a scale of " +
                                       std::to_string(o.scale) + " m");
  // Openings sit in the building's first wall: parent there, children here.
  std::optional<int> wall;
  for (size_t s = 0; s < building.surfaces.size() && !wall; ++s) {
    if (building.surfaces[s]["type"] == "WallSurface") wall = static_cast<int>(s);
  }
  if (wall) {
    ordered_json children = ordered_json::array();
    for (size_t s = 0; s < building.surfaces.size(); ++s) {
      const std::string type = building.surfaces[s]["type"];
      if (type != "Window" && type != "Door") continue;
      building.surfaces[s]["parent"] = *wall;
      children.push_back(s);
    }
    if (!children.empty()) building.surfaces[*wall]["children"] = std::move(children);
  }

  // The building first, then its installations (map order: by group).
  ordered_json city_objects = {{o.building_id, {{"type", "Building"}}}};
  ordered_json children = ordered_json::array();
  for (const auto& [g, set] : installations) {
    const std::string id = o.building_id + "-" + soup.groups[g].name;
    children.push_back(id);
    ordered_json attributes = {{"component_id", soup.groups[g].name}};
    const auto component = o.component_of_group.find(soup.groups[g].name);
    if (component != o.component_of_group.end()) attributes["component"] = component->second;
    city_objects[id] = {{"type", "BuildingInstallation"},
                        {"attributes", attributes},
                        {"parents", ordered_json::array({o.building_id})},
                        {"geometry", ordered_json::array({set.geometry(false)})}};
  }
  ordered_json& building_object = city_objects[o.building_id];
  if (!children.empty()) building_object["children"] = children;
  building_object["geometry"] = building.boundaries.empty()
                                    ? ordered_json::array()
                                    : ordered_json::array({building.geometry(true)});
  ordered_json doc = {
      {"type", "CityJSON"},
      {"version", "2.0"},
      {"transform",
       {{"scale", {o.scale, o.scale, o.scale}}, {"translate", {low[0], low[1], low[2]}}}}};
  if (!o.reference_system.empty()) doc["metadata"] = {{"referenceSystem", o.reference_system}};
  doc["CityObjects"] = std::move(city_objects);
  doc["vertices"] = std::move(vertices);

  Diagnostics d;
  if (collapsed > 0)
    d.warning("", 0,
              "building " + o.building_id + ": " + std::to_string(collapsed) +
                  " face(s) left out, their corners one vertex at a scale of " +
                  std::to_string(o.scale) + " m");
  return make_result(doc.dump(), std::move(d));
}

Diagnostics write_cityjson(const MeshSoup& soup, const std::filesystem::path& path,
                           const CityJsonOptions& options) {
  Result<std::string> text = cityjson_text(soup, options);
  Diagnostics d = text.diagnostics;
  if (text) d.append(detail::write_file_atomically(path, *text));
  return d;
}

}  // namespace semanticmesh::io
