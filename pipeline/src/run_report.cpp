#include "run_report.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <string_view>

#include "journal.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/io/durable_file.hpp"

namespace semanticmesh::pipeline::run_report {
namespace {

using nlohmann::json;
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

std::string csv_number(const json& v) {
  return v.is_number_float() ? format_double(v.get<double>()) : v.dump();
}

std::string csv_line(const json& c) {
  std::string l = csv_field(c["id"].get<std::string>());
  for (const char* key :
       {"building", "component", "status", "reason", "failure", "group", "frames", "texture"}) {
    l += ',';
    l += csv_field(c.value(key, ""));
  }
  for (const char* key : {"rim_noise", "faces_removed", "faces_added", "alpha"}) {
    l += ',';
    l += csv_number(c[key]);
  }
  l += ',';
  l += c.value("expect", "");
  l += ',';
  l += csv_number(c["seconds"]["fuse"]);
  return l + "\n";
}

struct Counts {
  Totals t;
  size_t expected_fuse = 0, fused_as_expected = 0, expected_reject = 0, rejected_as_expected = 0;
  double fuse_seconds = 0;

  void add(const json& c) {
    const std::string status = c["status"].get<std::string>();
    const std::string expect = c.value("expect", "");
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
  }
};

// Streams to "<path>.part"; commit() puts it in place, durable, or says to `events` why not
// (the file named, nothing of it left).
class PartFile {
 public:
  explicit PartFile(const std::filesystem::path& path) : file_(path) {}
  PartFile& operator<<(std::string_view text) {
    file_.write(text);
    return *this;
  }
  bool commit(const JobEvents& events) {
    const Diagnostics d = file_.commit();
    events.say(d);
    return !d.has_errors();
  }

 private:
  io::AtomicFile file_;
};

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

Totals write(const std::filesystem::path& out, const Summary& s, const JobEvents& events) {
  // What the journal holds: the last line per building (their offsets) and per tile.
  std::map<std::string, uint64_t> building_at;
  std::map<std::string, json> tiles;
  Journal::for_each(s.journal, [&](const json& e, uint64_t offset) {
    const std::string type = e.value("type", "");
    if (type == "building") building_at[e["record"]["id"].get<std::string>()] = offset;
    if (type == "tile") tiles[e["record"]["tile"].get<std::string>()] = e["record"];
  });
  std::ifstream journal(s.journal, std::ios::binary);
  auto building = [&](uint64_t offset) { return Journal::read_at(journal, offset)["record"]; };

  Counts n;  // first pass: the totals, which the report states first
  for (const auto& [id, offset] : building_at) {
    const json b = building(offset);
    ++n.t.buildings;
    n.t.incomplete_buildings += !b["complete"].get<bool>();
    n.fuse_seconds += b["seconds"].value("fuse", 0.0);
    for (const json& c : b["components"])
      n.add(c);
  }
  for (const ordered_json& c : s.others)
    n.add(json(c));

  ordered_json seconds = s.seconds;
  const double wall = seconds.value("wall", 0.0);
  seconds["fuse"] = n.fuse_seconds;
  seconds["components_per_second"] = wall > 0 ? static_cast<double>(n.t.placements) / wall : 0.0;
  seconds["buildings_per_second"] = wall > 0 ? static_cast<double>(n.t.buildings) / wall : 0.0;
  seconds["threads"] = s.threads;
  ordered_json head;
  head["inputs"] = s.inputs;
  head["totals"] = {
      {"placements", n.t.placements},
      {"fused", n.t.fused},
      {"rejected", n.t.rejected},
      {"failed", n.t.failed},
      {"success_rate",
       n.t.placements ? static_cast<double>(n.t.fused) / static_cast<double>(n.t.placements) : 0.0},
      {"expected_fuse", n.expected_fuse},
      {"fused_as_expected", n.fused_as_expected},
      {"expected_reject", n.expected_reject},
      {"rejected_as_expected", n.rejected_as_expected},
      {"buildings", n.t.buildings},
      {"incomplete_buildings", n.t.incomplete_buildings + s.lost_buildings.size()},
      {"tiles", s.tiles_total},
      {"tiles_unreadable", s.tile_problems.size()},
      {"buildings_lost_with_their_tiles", s.lost_buildings},
      {"buildings_not_written", s.unwritten_buildings},
      {"tiles_not_written", s.unwritten_tiles}};
  head["seconds"] = seconds;
  head["failed_tiles"] = ordered_json::array();
  for (const ordered_json& t : s.tile_problems)
    head["failed_tiles"].push_back(t["tile"]);
  head["tile_problems"] = s.tile_problems;
  head["input_warnings"] = s.input_warnings;
  std::vector<ordered_json> others = s.others;
  std::sort(others.begin(), others.end(), [](const ordered_json& a, const ordered_json& b) {
    return a["index"].get<size_t>() < b["index"].get<size_t>();
  });
  head["placements_without_building"] = others;
  head["tiles"] = ordered_json::array();
  for (const auto& [name, t] : tiles)
    head["tiles"].push_back(ordered_json(t));

  // Second pass: the buildings, one line each, and the CSV alongside.
  PartFile report(out / "report.json"), csv(out / "components.csv");
  std::string text = head.dump(1, ' ', false, json::error_handler_t::replace);
  text.pop_back();  // the closing brace: the buildings go in before it
  while (!text.empty() && text.back() == '\n')
    text.pop_back();
  report << text << ",\n \"buildings\": [";
  csv << "placement,building,component,status,reason,failure,group,frames,texture,rim_noise,"
         "faces_removed,faces_added,alpha,expect,fuse_seconds\n";
  bool first = true;
  for (const auto& [id, offset] : building_at) {
    const json b = building(offset);
    report << (first ? "\n  " : ",\n  ") << b.dump(-1, ' ', false, json::error_handler_t::replace);
    first = false;
    for (const json& c : b["components"])
      csv << csv_line(c);
  }
  report << "\n ]\n}\n";
  for (const ordered_json& c : others)
    csv << csv_line(json(c));
  const bool a = report.commit(events);
  const bool b = csv.commit(events);
  n.t.written = a && b;
  n.t.incomplete_buildings += s.lost_buildings.size();
  n.t.unwritten_buildings = s.unwritten_buildings.size();
  n.t.unwritten_tiles = s.unwritten_tiles.size();
  return n.t;
}

}  // namespace semanticmesh::pipeline::run_report
