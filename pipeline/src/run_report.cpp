#include "run_report.hpp"

#include <algorithm>
#include <iostream>

#include "commands.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/io/text_file.hpp"

namespace semanticmesh::pipeline::run_report {
namespace {

using nlohmann::ordered_json;

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_number(const ordered_json& v) {
  return v.is_number_float() ? format_double(v.get<double>()) : v.dump();
}

}  // namespace

ordered_json account_json(const tiling::TileAccount& t) {
  return {{"tile", t.name},
          {"faces_in", t.faces_in},
          {"faces_to_buildings", t.faces_to_buildings},
          {"faces_to_remainder", t.faces_to_remainder},
          {"area_in", t.area_in},
          {"area_to_buildings", t.area_to_buildings},
          {"area_to_remainder", t.area_to_remainder},
          {"pieces", t.pieces},
          {"pieces_split_face_by_face", t.pieces_split}};
}

Totals write(const std::filesystem::path& out, Summary s) {
  auto by = [](const char* key) {
    return [key](const ordered_json& a, const ordered_json& b) {
      return a[key].get<std::string>() < b[key].get<std::string>();
    };
  };
  std::sort(s.buildings.begin(), s.buildings.end(), by("id"));
  std::sort(s.tiles.begin(), s.tiles.end(), by("tile"));
  std::vector<const ordered_json*> all;
  for (const ordered_json& b : s.buildings) {
    for (const ordered_json& c : b["components"])
      all.push_back(&c);
  }
  for (const ordered_json& c : s.others)
    all.push_back(&c);
  std::sort(all.begin(), all.end(), [](const ordered_json* a, const ordered_json* b) {
    return (*a)["index"].get<size_t>() < (*b)["index"].get<size_t>();
  });

  Totals t;
  size_t expected_fuse = 0, fused_as_expected = 0, expected_reject = 0, rejected_as_expected = 0;
  std::string csv =
      "placement,building,component,status,reason,group,frames,rim_noise,faces_removed,"
      "faces_added,alpha,expect,fuse_seconds\n";
  for (const ordered_json* c : all) {
    const std::string status = (*c)["status"].get<std::string>();
    const std::string expect = c->value("expect", "");
    ++t.placements;
    t.fused += status == "fused";
    t.rejected += status == "rejected";
    t.failed += status == "failed";
    if (expect == "fuse") {
      ++expected_fuse;
      fused_as_expected += status == "fused";
    } else if (expect == "reject") {
      ++expected_reject;
      rejected_as_expected += status != "fused";
    }
    csv += csv_field((*c)["id"].get<std::string>()) + "," +
           csv_field((*c)["building"].get<std::string>()) + "," +
           csv_field((*c)["component"].get<std::string>()) + "," + status + "," +
           csv_field((*c)["reason"].get<std::string>()) + "," +
           csv_field((*c)["group"].get<std::string>()) + "," +
           csv_field((*c)["frames"].get<std::string>()) + "," + csv_number((*c)["rim_noise"]) +
           "," + csv_number((*c)["faces_removed"]) + "," + csv_number((*c)["faces_added"]) + "," +
           csv_number((*c)["alpha"]) + "," + expect + "," + csv_number((*c)["seconds"]["fuse"]) +
           "\n";
  }
  double fuse_seconds = 0;
  for (const ordered_json& b : s.buildings) {
    ++t.buildings;
    t.incomplete_buildings += !b["complete"].get<bool>();
    fuse_seconds += b["seconds"]["fuse"].get<double>();
  }
  const double wall = s.seconds.value("wall", 0.0);
  s.seconds["fuse"] = fuse_seconds;
  s.seconds["components_per_second"] = wall > 0 ? static_cast<double>(t.placements) / wall : 0.0;
  s.seconds["buildings_per_second"] = wall > 0 ? static_cast<double>(t.buildings) / wall : 0.0;
  s.seconds["threads"] = s.threads;

  ordered_json report;
  report["inputs"] = s.inputs;
  report["totals"] = {
      {"placements", t.placements},
      {"fused", t.fused},
      {"rejected", t.rejected},
      {"failed", t.failed},
      {"success_rate",
       t.placements ? static_cast<double>(t.fused) / static_cast<double>(t.placements) : 0.0},
      {"expected_fuse", expected_fuse},
      {"fused_as_expected", fused_as_expected},
      {"expected_reject", expected_reject},
      {"rejected_as_expected", rejected_as_expected},
      {"buildings", t.buildings},
      {"incomplete_buildings", t.incomplete_buildings},
      {"tiles", s.tiles_total},
      {"tiles_unreadable", s.failed_tiles.size()},
      {"buildings_lost_with_their_tiles", s.lost_buildings}};
  report["seconds"] = s.seconds;
  report["failed_tiles"] = s.failed_tiles;
  report["placements_without_building"] = s.others;
  report["tiles"] = s.tiles;
  report["buildings"] = s.buildings;
  const Diagnostics a = io::write_text_file(out / "report.json", report.dump(1) + "\n");
  const Diagnostics b = io::write_text_file(out / "components.csv", csv);
  print_diagnostics(a);
  print_diagnostics(b);
  t.written = !a.has_errors() && !b.has_errors();
  return t;
}

}  // namespace semanticmesh::pipeline::run_report
