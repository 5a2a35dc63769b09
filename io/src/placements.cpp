#include "semanticmesh/io/placements.hpp"

#include <cmath>
#include <unordered_map>

#include "crs_known.hpp"
#include "file_bytes.hpp"
#include "json_file.hpp"
#include "semanticmesh/core/text.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using detail::describe;
using detail::get_vec3;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr std::string_view kEpsgUrn = "urn:ogc:def:crs:EPSG:";

bool finite(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
bool zero(const Vec3& v) {
  return v[0] == 0 && v[1] == 0 && v[2] == 0;
}

// What makes a placement unusable once its fields are typed right; shared by the reader
// (which skips it) and the writer (which refuses it), so nothing written is ever skipped.
std::string problem_of(const Placement& p) {
  if (p.component.empty()) return "component is empty";
  if (!finite(p.centre)) return "coordinates are not finite";
  if (!finite(p.normal)) return "normal is not finite";
  if (!finite(p.up)) return "up is not finite";
  if (zero(p.normal)) return "normal is zero-length (it must point out of the facade)";
  if (zero(p.up)) return "up is zero-length";
  if (!std::isfinite(p.width)) return "width is not finite";
  if (!std::isfinite(p.height)) return "height is not finite";
  if (p.depth && !std::isfinite(*p.depth)) return "depth is not finite";
  if (!p.texture.empty() && p.texture != "photo" && p.texture != "library")
    return "texture is '" + p.texture + "', expected \"photo\" or \"library\"";
  if (!p.expect.empty() && p.expect != "fuse" && p.expect != "reject")
    return "expect is '" + p.expect + "', expected \"fuse\" or \"reject\"";
  return {};
}

// The crs member, or an error message. Absent or null: unknown CRS.
std::optional<Crs> parse_crs_member(const json& root, std::string& problem) {
  const auto it = root.find("crs");
  if (it == root.end() || it->is_null()) return std::nullopt;
  const json& crs = *it;
  if (!crs.is_object() || crs.value("type", json()) != "name" || !crs.contains("properties") ||
      !crs["properties"].is_object() || !crs["properties"].contains("name") ||
      !crs["properties"]["name"].is_string()) {
    problem =
        "\"crs\" must be {\"type\": \"name\", \"properties\": {\"name\": "
        "\"urn:ogc:def:crs:EPSG::<code>\"}} (or leave it out when the CRS is unknown)";
    return std::nullopt;
  }
  const std::string name = crs["properties"]["name"].get<std::string>();
  std::string text = name;
  // "urn:ogc:def:crs:EPSG::32650" or with a version, "urn:ogc:def:crs:EPSG:6.6:32650".
  if (name.size() > kEpsgUrn.size() && name.starts_with(kEpsgUrn)) {
    text = "EPSG:";
    text += name.substr(name.rfind(':') + 1);
  }
  Result<Crs> parsed = parse_crs(text);
  if (!parsed) {
    problem = "crs name '" + name.substr(0, 80) + "' is not understood: ";
    problem += parsed.diagnostics.items().at(0).message;
    problem += " (or urn:ogc:def:crs:EPSG::<code>)";
    return std::nullopt;
  }
  if (std::string why = detail::unknown_crs_problem(*parsed); !why.empty()) {
    problem = "crs: " + why;
    return std::nullopt;
  }
  return *parsed;
}

// Property readers: false with `problem` set when the property is missing (and required)
// or has the wrong type. null counts as absent.
const json* property(const json& props, const char* key, bool required, const char* what,
                     std::string& problem) {
  const auto it = props.find(key);
  if (it != props.end() && !it->is_null()) return &*it;
  if (required) {
    problem = "no ";
    problem += key;
    problem += " (";
    problem += what;
    problem += ")";
  }
  return nullptr;
}

bool wrong_type(const char* key, const json& value, const char* expected, std::string& problem) {
  problem = key;
  problem += " is " + describe(value) + ", expected " + expected;
  return false;
}

bool get_string(const json& props, const char* key, bool required, std::string& out,
                std::string& problem) {
  const json* v = property(props, key, required, "a string", problem);
  if (!v) return !required;
  if (!v->is_string()) return wrong_type(key, *v, "a string", problem);
  out = v->get<std::string>();
  return true;
}

bool get_number(const json& props, const char* key, bool required, std::optional<double>& out,
                std::string& problem) {
  const json* v = property(props, key, required, "a number, metres", problem);
  if (!v) return !required;
  if (!v->is_number()) return wrong_type(key, *v, "a number", problem);
  out = v->get<double>();
  return true;
}

bool get_vector(const json& props, const char* key, Vec3& out, std::string& problem) {
  const json* v = property(props, key, true, "3 numbers", problem);
  if (!v) return false;
  std::string why;
  if (get_vec3(*v, out, why)) return true;
  problem = key;
  problem += ": " + why;
  return false;
}

// One feature as a placement, or the reason it is skipped.
std::optional<Placement> parse_feature(const json& f, std::string& problem) {
  if (!f.is_object()) {
    problem = "the feature is " + describe(f) + ", expected an object";
    return std::nullopt;
  }
  if (f.value("type", json()) != "Feature") {
    problem = "\"type\" is not \"Feature\"";
    return std::nullopt;
  }
  const auto props = f.find("properties");
  if (props == f.end() || !props->is_object()) {
    problem = "no \"properties\" object";
    return std::nullopt;
  }
  Placement p;
  std::optional<double> width, height;
  if (!get_string(*props, "id", true, p.id, problem)) return std::nullopt;
  if (p.id.empty()) {
    problem = "id is empty";
    return std::nullopt;
  }
  const auto geometry = f.find("geometry");
  if (geometry == f.end() || !geometry->is_object() || geometry->value("type", json()) != "Point" ||
      !geometry->contains("coordinates")) {
    problem = "geometry is not a Point with coordinates";
    return std::nullopt;
  }
  const json& coordinates = (*geometry)["coordinates"];
  if (coordinates.is_array() && coordinates.size() == 2) {
    problem = "the Point has 2 coordinates (2D); a placement needs x, y, z";
    return std::nullopt;
  }
  std::string why;
  if (!get_vec3(coordinates, p.centre, why)) {
    problem = "coordinates: " + why;
    return std::nullopt;
  }
  const bool ok = get_string(*props, "building", false, p.building, problem) &&
                  get_string(*props, "component", true, p.component, problem) &&
                  get_vector(*props, "normal", p.normal, problem) &&
                  get_vector(*props, "up", p.up, problem) &&
                  get_number(*props, "width", true, width, problem) &&
                  get_number(*props, "height", true, height, problem) &&
                  get_number(*props, "depth", false, p.depth, problem) &&
                  get_string(*props, "texture", false, p.texture, problem) &&
                  get_string(*props, "expect", false, p.expect, problem) &&
                  get_string(*props, "reason", false, p.reason, problem);
  if (!ok) return std::nullopt;
  p.width = *width;
  p.height = *height;
  problem = problem_of(p);
  if (!problem.empty()) return std::nullopt;
  return p;
}

ordered_json vec_json(const Vec3& v) {
  ordered_json a = ordered_json::array();
  for (const double x : v)
    a.push_back(x);
  return a;
}

ordered_json feature_json(const Placement& p) {
  ordered_json props = ordered_json::object();
  props["id"] = p.id;
  if (!p.building.empty()) props["building"] = p.building;
  props["component"] = p.component;
  props["normal"] = vec_json(p.normal);
  props["up"] = vec_json(p.up);
  props["width"] = p.width;
  props["height"] = p.height;
  if (p.depth) props["depth"] = *p.depth;
  if (!p.texture.empty()) props["texture"] = p.texture;
  if (!p.expect.empty()) props["expect"] = p.expect;
  if (!p.reason.empty()) props["reason"] = p.reason;
  ordered_json f = ordered_json::object();
  f["type"] = "Feature";
  f["geometry"] = ordered_json::object();
  f["geometry"]["type"] = "Point";
  f["geometry"]["coordinates"] = vec_json(p.centre);
  f["properties"] = std::move(props);
  return f;
}

}  // namespace

Result<PlacementSet> read_placements(const fs::path& path) {
  Result<std::string> text = detail::read_file_bytes(path);
  if (!text) return {std::nullopt, std::move(text.diagnostics)};
  return parse_placements(*text, path.string());
}

Result<PlacementSet> parse_placements(std::string_view text, const std::string& file) {
  // Features are turned into placements as the parser completes each one, and dropped
  // from the tree: a district's file is tens of MB, its JSON tree ten times that.
  PlacementSet set;
  Diagnostics diags;
  std::unordered_map<std::string, size_t> first_with_id;
  std::string top_key;
  size_t index = 0;
  auto feature = [&](const json& f) {
    const size_t i = index++;
    std::string problem;
    std::optional<Placement> p = parse_feature(f, problem);
    if (p) {
      const auto [it, fresh] = first_with_id.emplace(p->id, i);
      if (fresh) {
        set.placements.push_back(std::move(*p));
        return;
      }
      problem =
          "duplicate id (features[" + std::to_string(it->second) + "] has it too and is kept)";
    }
    // Name the placement by id where it has a usable one, else by its place in the file.
    UnreadPlacement unread;
    unread.feature = i;
    unread.reason = problem;
    if (f.is_object() && f.contains("properties") && f["properties"].is_object()) {
      const json& props = f["properties"];
      auto string_of = [&](const char* key) {
        const json v = props.value(key, json());
        return v.is_string() ? v.get<std::string>() : std::string();
      };
      unread.id = string_of("id");
      unread.building = string_of("building");
      unread.component = string_of("component");
    }
    std::string m = "placement ";
    m += unread.id.empty() ? "features[" + std::to_string(i) + "]" : unread.id;
    m += ": skipped: ";
    m += problem;
    diags.warning(file, 0, std::move(m));
    set.unread.push_back(std::move(unread));
  };
  const json::parser_callback_t consume = [&](int depth, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::key && depth == 1) top_key = parsed.get<std::string>();
    if (depth == 2 && top_key == "features" &&
        (event == json::parse_event_t::object_end || event == json::parse_event_t::array_end ||
         event == json::parse_event_t::value)) {
      feature(parsed);
      return false;
    }
    return true;
  };
  // Python's json module writes NaN and Infinity, which JSON has not: such a number makes
  // its placement unusable (skipped below, with the reason), not the whole file.
  std::string quoted;
  const int64_t non_json_line = detail::quote_non_finite_literals(text, quoted);
  if (non_json_line > 0) {
    diags.warning(file, non_json_line,
                  "NaN or Infinity is not JSON (Python's json writes it for non-finite "
                  "floats); read as a non-finite number, which leaves its placement out");
    text = quoted;
  }
  Result<json> doc = detail::parse_json(text, file, consume);
  if (!doc) return {std::nullopt, std::move(doc.diagnostics)};
  const json& root = *doc;
  if (!root.is_object() || root.value("type", json()) != "FeatureCollection") {
    return make_error<PlacementSet>(file, 0,
                                    "not a GeoJSON FeatureCollection (expected {\"type\": "
                                    "\"FeatureCollection\", \"features\": [...]})");
  }
  const auto features = root.find("features");
  if (features == root.end() || !features->is_array()) {
    return make_error<PlacementSet>(file, 0,
                                    "the FeatureCollection has no \"features\" array (write "
                                    "\"features\": [] for none)");
  }
  std::string problem;
  set.crs = parse_crs_member(root, problem);
  if (!problem.empty()) return make_error<PlacementSet>(file, 0, problem);
  return make_result(std::move(set), std::move(diags));
}

std::string format_placements_header(const std::optional<Crs>& crs_in) {
  std::string out = "{\"type\":\"FeatureCollection\"";
  if (crs_in) {
    ordered_json crs = ordered_json::object();
    crs["type"] = "name";
    crs["properties"] = ordered_json::object();
    std::string name = to_string(*crs_in);
    if (crs_in->kind == Crs::Kind::Epsg) {
      name = kEpsgUrn;
      name += ':';
      name += std::to_string(crs_in->epsg);
    }
    crs["properties"]["name"] = std::move(name);
    out += ",\"crs\":";
    out += detail::dump_json(crs);
  }
  out += ",\"features\":[";
  return out;
}

std::string format_placement_feature(const Placement& p) {
  return detail::dump_json(feature_json(p));
}

std::string format_placements_footer(bool empty) {
  return empty ? "]}\n" : "\n]}\n";
}

std::string format_placements(const PlacementSet& set) {
  // Built by hand around nlohmann's compact dumps so each feature is one line: files
  // diff and grep by placement, and stay small.
  std::string out = format_placements_header(set.crs);
  for (size_t i = 0; i < set.placements.size(); ++i) {
    out += i == 0 ? "\n" : ",\n";
    out += format_placement_feature(set.placements[i]);
  }
  out += format_placements_footer(set.placements.empty());
  return out;
}

Diagnostics write_placements(const fs::path& path, const PlacementSet& set) {
  const std::string file = path.string();
  Diagnostics diags;
  std::unordered_map<std::string_view, size_t> first_with_id;
  for (size_t i = 0; i < set.placements.size(); ++i) {
    const Placement& p = set.placements[i];
    std::string problem = problem_of(p);
    if (p.id.empty()) problem = "id is empty";
    const auto [it, fresh] = first_with_id.emplace(p.id, i);
    if (problem.empty() && !fresh) {
      problem = "duplicate id (placements[" + std::to_string(it->second) + "] has it too)";
    }
    if (problem.empty()) continue;
    std::string m = "placement ";
    m += p.id.empty() ? "placements[" + std::to_string(i) + "]" : p.id;
    m += ": ";
    m += problem;
    m += "; nothing was written";
    diags.error(file, 0, std::move(m));
  }
  if (diags.has_errors()) return diags;
  return detail::write_file_atomically(path, format_placements(set));
}

}  // namespace semanticmesh::io
