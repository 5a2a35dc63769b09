#include "semanticmesh/io/mtl.hpp"

#include <cmath>

#include "file_bytes.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/io/jpeg.hpp"

namespace semanticmesh::io {

namespace fs = std::filesystem;

namespace {

// Number of arguments each map_* option takes (MTL spec, "Options for texture map").
int option_arity(std::string_view opt) {
  if (opt == "-blendu" || opt == "-blendv" || opt == "-cc" || opt == "-clamp" ||
      opt == "-imfchan" || opt == "-texres" || opt == "-bm" || opt == "-type")
    return 1;
  if (opt == "-mm") return 2;
  if (opt == "-o" || opt == "-s" || opt == "-t") return 3;
  return 0;
}

// Splits "map_Kd -s 1 1 1 my texture.jpg" into options and file name (which may hold
// spaces). -o/-s/-t take one to three numbers; the last token is always the file's.
void split_map_statement(std::string_view rest, std::string& options, std::string& file) {
  const std::string_view r = trim(rest);
  const std::vector<std::string_view> tokens = split(r, " \t");
  size_t i = 0;
  while (i + 1 < tokens.size() && tokens[i].size() > 1 && tokens[i][0] == '-') {
    const std::string_view opt = tokens[i];
    const bool numeric_triple = opt == "-o" || opt == "-s" || opt == "-t";
    const int arity = option_arity(opt);
    size_t j = i + 1;
    double d;
    for (int taken = 0; taken < arity && j + 1 < tokens.size(); ++taken, ++j) {
      if (numeric_triple && !parse_double(tokens[j], d)) break;
    }
    i = j;
  }
  if (tokens.empty()) {
    options.clear();
    file.clear();
    return;
  }
  const size_t file_start = static_cast<size_t>(tokens[i].data() - r.data());
  options = std::string(trim(r.substr(0, file_start)));
  file = std::string(r.substr(file_start));
}

}  // namespace

void read_mtl(const fs::path& path, std::vector<Material>& materials, Diagnostics& diags) {
  Result<std::string> bytes = detail::read_file_bytes(path);
  if (!bytes) {
    for (Diagnostic d : bytes.diagnostics) {
      d.severity = Severity::Warning;
      d.message += "; its materials will have no texture";
      d.lost = Lost::Appearance;
      diags.add(std::move(d));
    }
    return;
  }
  const std::string name = path.string();
  std::string_view text = *bytes;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  Material* current = nullptr;
  int64_t line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t eol = text.find_first_of("\r\n", pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = trim(text.substr(pos, eol - pos));
    ++line_no;
    pos = eol + 1;
    if (eol < text.size() && text[eol] == '\r' && pos < text.size() && text[pos] == '\n') ++pos;
    if (line.empty() || line[0] == '#') continue;
    const size_t sp = line.find_first_of(" \t");
    const std::string_view kw = line.substr(0, sp);
    const std::string_view rest =
        sp == std::string_view::npos ? std::string_view{} : trim(line.substr(sp));
    if (kw == "newmtl") {
      if (rest.empty()) {
        diags.warning(name, line_no, "newmtl without a name; its statements are ignored");
        current = nullptr;
        continue;
      }
      materials.push_back({});
      current = &materials.back();
      current->name = std::string(rest);
      continue;
    }
    if (!current) {
      diags.warning(name, line_no, "statement before any newmtl ignored");
      continue;
    }
    if (kw == "Kd") {
      const auto parts = split(rest, " \t");
      std::array<double, 3> kd{};
      bool ok = parts.size() == 3;
      for (size_t i = 0; ok && i < 3; ++i)
        ok = parse_double(parts[i], kd[i]) && std::isfinite(kd[i]);
      if (!ok) {
        diags.warning(name, line_no, "Kd expects three finite numbers; ignored");
        current->other_statements.emplace_back(line);
      } else {
        current->diffuse = kd;
      }
    } else if (kw == "map_Kd") {
      split_map_statement(rest, current->texture_options, current->texture);
      if (current->texture.empty()) {
        diags.warning(name, line_no, "map_Kd without a file name", Lost::Appearance);
        continue;
      }
      std::string file = current->texture;
      for (char& c : file) {
        if (c == '\\') c = '/';  // files written on Windows
      }
      current->texture_path =
          fs::path(file).is_absolute() ? fs::path(file) : path.parent_path() / file;
      std::error_code ec;
      if (!fs::exists(current->texture_path, ec)) {
        diags.warning(name, line_no,
                      "texture '" + current->texture + "' of material '" + current->name +
                          "' not found (looked for " + current->texture_path.string() + ")",
                      Lost::Appearance);
      } else if (const std::string problem = image_problem(current->texture_path);
                 !problem.empty()) {
        diags.warning(name, line_no,
                      "texture '" + current->texture + "' of material '" + current->name +
                          "' cannot be used: " + current->texture_path.string() + ": " + problem,
                      Lost::Appearance);
      }
    } else {
      current->other_statements.emplace_back(line);
    }
  }
}

std::string format_mtl(const std::vector<Material>& materials, const fs::path& out_dir) {
  std::string out = "# written by SemanticMesh\n";
  for (const Material& m : materials) {
    out += "\nnewmtl " + m.name + "\n";
    if (m.diffuse) {
      out += "Kd ";
      for (int k = 0; k < 3; ++k) {
        append_double(out, (*m.diffuse)[k]);
        out += k < 2 ? ' ' : '\n';
      }
    }
    for (const std::string& s : m.other_statements)
      out += s + "\n";
    if (!m.texture.empty()) {
      std::string file = m.texture;
      if (!m.texture_path.empty()) {
        std::error_code ec;
        const fs::path absolute = fs::absolute(m.texture_path, ec);
        // An empty out_dir (a file named without a folder) is the current directory.
        const fs::path dir = fs::absolute(out_dir.empty() ? fs::path(".") : out_dir, ec);
        const fs::path rel = ec ? fs::path() : fs::relative(absolute, dir, ec);
        if (!ec && !rel.empty()) file = rel.generic_string();
      }
      out += "map_Kd ";
      if (!m.texture_options.empty()) out += m.texture_options + " ";
      out += file + "\n";
    }
  }
  return out;
}

}  // namespace semanticmesh::io
