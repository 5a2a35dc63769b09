// ContextCapture metadata.xml. The stack has no XML library, and this file is three
// elements deep with no namespaces or attributes we need: a small tolerant scanner
// (elements, character data, entities, comments, CDATA, processing instructions) is
// less code and fewer packages than linking one, and it reports lines the way every
// other reader here does.

#include "semanticmesh/io/tileset_metadata.hpp"

#include <charconv>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "crs_known.hpp"
#include "file_bytes.hpp"
#include "semanticmesh/core/text.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;

struct Element {
  std::string name;
  size_t offset = 0;  // of the start tag; turned into a line only when reported
  std::string text;   // character data directly inside, entities decoded
  std::vector<Element> children;
};

void append_utf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The five predefined entities and character references; anything else is kept as
// written (tolerant: a stray '&' in hand-edited files must not lose the SRS).
void append_decoded(std::string& out, std::string_view text) {
  size_t p = 0;
  while (p < text.size()) {
    const size_t amp = text.find('&', p);
    out.append(text.substr(p, amp == std::string_view::npos ? amp : amp - p));
    if (amp == std::string_view::npos) return;
    const size_t semi = text.find(';', amp);
    const std::string_view ref =
        semi == std::string_view::npos ? std::string_view{} : text.substr(amp + 1, semi - amp - 1);
    std::optional<char> named;
    if (ref == "lt") named = '<';
    if (ref == "gt") named = '>';
    if (ref == "amp") named = '&';
    if (ref == "quot") named = '"';
    if (ref == "apos") named = '\'';
    uint32_t cp = 0;
    bool numeric = false;
    if (ref.size() > 1 && ref[0] == '#') {
      const bool hex = ref[1] == 'x' || ref[1] == 'X';
      const std::string_view digits = ref.substr(hex ? 2 : 1);
      auto [ptr, ec] =
          std::from_chars(digits.data(), digits.data() + digits.size(), cp, hex ? 16 : 10);
      numeric = !digits.empty() && ec == std::errc() && ptr == digits.data() + digits.size() &&
                cp <= 0x10FFFF;
    }
    if (named) {
      out += *named;
    } else if (numeric) {
      append_utf8(out, cp);
    } else {
      out += '&';
      p = amp + 1;
      continue;
    }
    p = semi + 1;
  }
}

std::string escape_xml(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

class XmlScanner {
 public:
  // metadata.xml is three elements deep; a document far deeper is something else.
  static constexpr size_t kMaxDepth = 100;

  XmlScanner(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  // The top-level elements, or nullopt with the reason in diagnostics().
  std::optional<std::vector<Element>> parse() {
    std::vector<Element> roots;
    std::vector<Element> open;
    size_t p = 0;
    while (p < text_.size()) {
      const size_t lt = text_.find('<', p);
      // Character data outside the root (whitespace, stray text) is not ours to judge.
      if (!open.empty()) append_decoded(open.back().text, text_.substr(p, lt - p));
      if (lt == std::string_view::npos) break;
      const std::string_view at = text_.substr(lt);
      if (at.starts_with("<!") || at.starts_with("<?")) {
        // Markup that is not an element: skip it whole (CDATA keeps its text verbatim).
        const Skip s = skip_for(at);
        const size_t end = text_.find(s.terminator, lt + 2);
        if (end == std::string_view::npos) {
          std::string m = s.what;
          m += " is never closed (no '";
          m += s.terminator;
          m += "'): the file is truncated or malformed";
          return fail(line_at(lt), std::move(m));
        }
        if (s.keep_text && !open.empty())
          open.back().text.append(text_.substr(lt + 9, end - lt - 9));
        p = end + s.terminator.size();
      } else if (at.starts_with("</")) {
        const std::string_view name = name_at(lt + 2);
        const size_t gt = text_.find('>', lt);
        // Lines are counted from the start, so only when one is reported: per end tag, a
        // file of many elements would take quadratic time.
        if (gt == std::string_view::npos)
          return fail(line_at(lt), "end tag </" + std::string(name) + "> is not closed by '>'");
        if (open.empty() || open.back().name != name) {
          std::string m = "end tag </" + std::string(name) + "> ";
          if (open.empty()) {
            m += "has no matching start tag";
          } else {
            m += "does not match <";
            m += open.back().name;
            m += "> opened at line " + std::to_string(line_at(open.back().offset));
          }
          return fail(line_at(lt), m + "; the file is malformed");
        }
        Element done = std::move(open.back());
        open.pop_back();
        (open.empty() ? roots : open.back().children).push_back(std::move(done));
        p = gt + 1;
      } else {
        Element e;
        e.name = std::string(name_at(lt + 1));
        e.offset = lt;
        if (e.name.empty()) return fail(line_at(lt), "'<' that starts no tag (write &lt; in text)");
        const size_t gt = tag_end(lt + 1 + e.name.size());
        if (gt == std::string_view::npos) {
          return fail(line_at(lt),
                      "start tag <" + e.name + " is not closed by '>' (truncated file?)");
        }
        p = gt + 1;
        if (text_[gt - 1] == '/') {
          (open.empty() ? roots : open.back().children).push_back(std::move(e));
        } else if (open.size() == kMaxDepth) {
          // The tree is freed recursively: a depth without bound would overflow the stack.
          std::string m = "elements nested more than ";
          m += std::to_string(kMaxDepth);
          m += " deep (at <";
          m += e.name.substr(0, 32);
          m += ">): not a tile set metadata file";
          return fail(line_at(lt), std::move(m));
        } else {
          open.push_back(std::move(e));
        }
      }
    }
    if (!open.empty()) {
      return fail(line_at(open.back().offset), "element <" + open.back().name +
                                                   "> is never closed (no </" + open.back().name +
                                                   ">): the file is truncated or malformed");
    }
    return roots;
  }

  Diagnostics& diagnostics() { return diags_; }
  int64_t line_at(size_t pos) const { return detail::line_at(text_, pos); }

 private:
  std::nullopt_t fail(int64_t line, std::string message) {
    diags_.error(file_, line, std::move(message));
    return std::nullopt;
  }

  struct Skip {
    std::string_view terminator;
    const char* what;
    bool keep_text = false;
  };
  Skip skip_for(std::string_view at) const {
    if (at.starts_with("<!--")) return {"-->", "comment"};
    if (at.starts_with("<![CDATA[")) return {"]]>", "CDATA section", true};
    if (at.starts_with("<?")) return {"?>", "processing instruction"};
    // DOCTYPE, possibly with an internal subset in brackets.
    const size_t gt = at.find('>');
    return {at.find('[') < gt ? "]>" : ">", "declaration"};
  }

  std::string_view name_at(size_t pos) const {
    constexpr std::string_view kEnds = " \t\r\n/>";
    size_t end = pos;
    while (end < text_.size() && kEnds.find(text_[end]) == std::string_view::npos)
      ++end;
    return text_.substr(pos, end - pos);
  }

  // The '>' ending a start tag, skipping quoted attribute values (which may hold '>').
  size_t tag_end(size_t pos) const {
    char quote = 0;
    for (; pos < text_.size(); ++pos) {
      const char c = text_[pos];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '>') {
        return pos;
      } else if (c == '<') {
        return std::string_view::npos;  // the next tag began: this one was never closed
      }
    }
    return std::string_view::npos;
  }

  std::string_view text_;
  const std::string& file_;
  Diagnostics diags_;
};

// The first child called `name`; later ones are ignored, with one warning (at the second)
// however many there are.
const Element* child(const Element& parent, std::string_view name, std::string_view text,
                     const std::string& file, Diagnostics& diags) {
  const Element* found = nullptr;
  const Element* second = nullptr;
  size_t more = 0;
  for (const Element& c : parent.children) {
    if (c.name != name) continue;
    if (!found) {
      found = &c;
    } else if (!second) {
      second = &c;
    } else {
      ++more;
    }
  }
  if (second) {
    std::string m = "second <";
    m += name;
    m += "> ignored (the one at line " + std::to_string(detail::line_at(text, found->offset));
    m += " is used)";
    if (more > 0) {
      m += "; ";
      m += std::to_string(more);
      m += " more after it ignored too";
    }
    diags.warning(file, detail::line_at(text, second->offset), std::move(m));
  }
  return found;
}

}  // namespace

Result<LocalFrame> read_tileset_metadata(const fs::path& metadata_xml) {
  const std::string file = metadata_xml.string();
  std::error_code ec;
  if (!fs::exists(metadata_xml, ec)) {
    return make_error<LocalFrame>(file, 0,
                                  "not found: expected the tile set's metadata.xml (ContextCapture "
                                  "writes it beside the Data folder)");
  }
  Result<std::string> bytes = detail::read_file_bytes(metadata_xml);
  if (!bytes) return {std::nullopt, std::move(bytes.diagnostics)};
  return parse_tileset_metadata(*bytes, file);
}

Result<LocalFrame> parse_tileset_metadata(std::string_view text, const std::string& file) {
  // A BOM is no line break, so dropping it keeps line numbers right.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);

  XmlScanner scanner(text, file);
  const std::optional<std::vector<Element>> roots = scanner.parse();
  Diagnostics diags = std::move(scanner.diagnostics());
  if (!roots) return {std::nullopt, std::move(diags)};

  const Element* meta = nullptr;
  for (const Element& r : *roots) {
    if (r.name == "ModelMetadata") {
      meta = &r;
      break;
    }
  }
  if (!meta) {
    std::string m = "no <ModelMetadata> element";
    if (!roots->empty()) {
      m += " (the document is <";
      m += roots->front().name;
      m += ">)";
    }
    m += ": not a ContextCapture tile set metadata file";
    diags.error(file, detail::line_at(text, roots->empty() ? 0 : roots->front().offset),
                std::move(m));
    return {std::nullopt, std::move(diags)};
  }

  LocalFrame frame;
  const Element* srs = child(*meta, "SRS", text, file, diags);
  if (!srs) {
    diags.error(file, detail::line_at(text, meta->offset),
                "<ModelMetadata> has no <SRS> element: add the tiles' CRS, e.g. "
                "<SRS>EPSG:32650</SRS>");
    return {std::nullopt, std::move(diags)};
  }
  Result<Crs> crs = parse_crs(srs->text);
  if (!crs) {
    for (const Diagnostic& d : crs.diagnostics)
      diags.error(file, detail::line_at(text, srs->offset), d.message);
    return {std::nullopt, std::move(diags)};
  }
  if (std::string why = detail::unknown_crs_problem(*crs); !why.empty()) {
    diags.error(file, detail::line_at(text, srs->offset), "<SRS>: " + why);
    return {std::nullopt, std::move(diags)};
  }
  frame.crs = std::move(*crs);

  // Absent: ContextCapture tiles in a geographic or ENU SRS have no offset.
  if (const Element* origin = child(*meta, "SRSOrigin", text, file, diags)) {
    Result<Vec3> o = parse_origin(origin->text);
    if (!o) {
      for (const Diagnostic& d : o.diagnostics)
        diags.error(file, detail::line_at(text, origin->offset), "<SRSOrigin>: " + d.message);
      return {std::nullopt, std::move(diags)};
    }
    frame.origin = *o;
  }
  return make_result(std::move(frame), std::move(diags));
}

Diagnostics write_tileset_metadata(const fs::path& metadata_xml, const LocalFrame& frame) {
  std::string out = "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<ModelMetadata version=\"1\">\n";
  out += "\t<SRS>";
  out += escape_xml(to_string(frame.crs));
  out += "</SRS>\n\t<SRSOrigin>";
  out += to_string(frame.origin);
  out += "</SRSOrigin>\n";
  // ContextCapture writes this block; readers that expect it find it.
  out += "\t<Texture>\n\t\t<ColorSource>Visible</ColorSource>\n\t</Texture>\n</ModelMetadata>\n";
  return detail::write_file_atomically(metadata_xml, out);
}

}  // namespace semanticmesh::io
