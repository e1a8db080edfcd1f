#include "services/report_html.hpp"

#include <cstdint>
#include <cstdio>
#include <span>

#include "hem/io/text.hpp"
#include "hem_db/sha256.hpp"
#include "hem_server/markup_text.hpp"

namespace hem::server::services::report {
namespace {

// The page: A4 with room for the running header and the page number; on screen a sheet on grey.
// Figures, table rows and list items are never cut at a page edge (break-inside: avoid), a short
// table moves whole to the next page, a long one repeats its head. No style attribute anywhere:
// the CSP allows this one style element by its hash.
constexpr std::string_view kStyle = R"(
* { box-sizing: border-box; }
html { font-family: "DejaVu Sans", "Liberation Sans", Arial, sans-serif; font-size: 9.5pt;
  line-height: 1.35; color: #111111; }
body { margin: 0; background: #d9d9d9; }
main { width: 210mm; max-width: 100%; margin: 6mm auto; padding: 14mm; background: #ffffff; }
@media print {
  body { background: none; }
  main { width: auto; margin: 0; padding: 0; }
}
header.report-head { border-bottom: 1.2pt solid #222222; padding-bottom: 2mm; margin-bottom: 3mm; }
h1 { font-size: 16pt; margin: 0 0 1mm; overflow-wrap: anywhere; }
.subtitle { color: #444444; margin: 0; }
h2 { font-size: 12pt; margin: 6mm 0 2mm; padding-bottom: 0.8mm; border-bottom: 0.6pt solid #888888;
  break-after: avoid; }
h3 { font-size: 10pt; margin: 4mm 0 1.5mm; break-after: avoid; }
p { margin: 1.2mm 0; }
p.lead { break-after: avoid; }
.na { color: #555555; font-style: italic; }
figure { margin: 2mm 0 4mm; break-inside: avoid; }
figure svg { display: block; width: 100%; height: auto; }
figcaption { font-size: 8.5pt; color: #333333; margin-top: 1mm; }
table { border-collapse: collapse; width: 100%; margin: 1.5mm 0 3mm; font-size: 8.5pt;
  break-inside: avoid; }
table.long { break-inside: auto; }
table.narrow { width: auto; }
thead { display: table-header-group; }
tr { break-inside: avoid; }
th { text-align: left; border-bottom: 0.8pt solid #222222; padding: 0.8mm 1.5mm;
  vertical-align: bottom; }
td { border-bottom: 0.4pt solid #bbbbbb; padding: 0.8mm 1.5mm; vertical-align: top;
  overflow-wrap: break-word; }
th.num, td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
dl.facts { display: grid; grid-template-columns: max-content 1fr; gap: 0.6mm 4mm;
  margin: 1.5mm 0 3mm; break-inside: avoid; }
dl.facts dt { color: #444444; }
dl.facts dd { margin: 0; overflow-wrap: anywhere; }
.user-text { white-space: pre-wrap; overflow-wrap: anywhere; }
ol.findings, ul.notes { margin: 1mm 0 3mm; padding-left: 6mm; }
ol.findings li, ul.notes li { break-inside: avoid; margin: 0.6mm 0; }
.mono { font-family: "DejaVu Sans Mono", monospace; font-size: 7.5pt; }
.cause { font-size: 11pt; font-weight: bold; }
)";

// Text as a CSS string's content: every character but letters, digits and spaces as an escape
// (\3c for <), so that no stored name can end the string or the style element.
std::string css_string_content(std::string_view raw) {
  const std::string valid = to_valid_utf8(raw);
  std::string out;
  for (std::size_t i = 0; i < valid.size();) {
    const auto lead = static_cast<unsigned char>(valid[i]);
    const std::size_t length = lead < 0x80 ? 1 : lead < 0xE0 ? 2 : lead < 0xF0 ? 3 : 4;
    std::uint32_t code = length == 1   ? lead
                         : length == 2 ? lead & 0x1Fu
                         : length == 3 ? lead & 0x0Fu
                                       : lead & 0x07u;
    for (std::size_t k = 1; k < length && i + k < valid.size(); ++k)
      code = (code << 6) | (static_cast<unsigned char>(valid[i + k]) & 0x3Fu);
    i += length;
    const bool plain = (code >= 'a' && code <= 'z') || (code >= 'A' && code <= 'Z') ||
                       (code >= '0' && code <= '9') || code == ' ';
    if (plain) {
      out.push_back(static_cast<char>(code));
      continue;
    }
    if (code < 0x20 || code == 0x7F) code = 0xFFFD;  // no control character in a header
    char buffer[12];
    std::snprintf(buffer, sizeof buffer, "\\%x ", static_cast<unsigned>(code));
    out.append(buffer);
  }
  return out;
}

std::string page_style(const PageHead& head) {
  std::string css = "\n@page { size: A4; margin: 17mm 14mm 15mm 14mm;\n";
  css += "  @top-left { content: \"" + css_string_content(head.running_left) +
         "\"; font-size: 8pt; color: #444444; }\n";
  css += "  @top-right { content: \"" + css_string_content(head.running_right) +
         "\"; font-size: 8pt; color: #444444; }\n";
  css +=
      "  @bottom-right { content: \"page \" counter(page) \" of \" counter(pages); "
      "font-size: 8pt; color: #444444; }\n}";
  return css + std::string(kStyle);
}

std::string base64(std::span<const std::uint8_t> bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) |
                            (i + 1 < bytes.size() ? std::uint32_t{bytes[i + 1]} << 8 : 0) |
                            (i + 2 < bytes.size() ? std::uint32_t{bytes[i + 2]} : 0);
    out.push_back(kAlphabet[(n >> 18) & 63]);
    out.push_back(kAlphabet[(n >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? kAlphabet[n & 63] : '=');
  }
  return out;
}

constexpr std::string_view kStyleOpen = "<style>", kStyleClose = "</style>";

}  // namespace

Html text(std::string_view plain) {
  return {escape_markup(plain)};
}

Html trusted(std::string markup) {
  return {std::move(markup)};
}

Html element(std::string_view tag, std::string_view attributes, const Html& content) {
  std::string out = "<";
  out.append(tag);
  if (!attributes.empty()) out.append(" ").append(attributes);
  out.append(">").append(content.markup).append("</").append(tag).append(">");
  return {std::move(out)};
}

Html not_available(std::string_view why) {
  return element("p", "class=\"na\"", text("Not available: " + std::string(why) + "."));
}

Html section(std::string_view id, std::string_view title, const Html& body) {
  std::string attributes = "id=\"";
  attributes.append(id).append("\"");
  return element("section", attributes, element("h2", "", text(title)) + body);
}

Html figure(std::string svg, std::string_view caption) {
  return element("figure", "", trusted(std::move(svg)) + element("figcaption", "", text(caption)));
}

Html table(const std::vector<Column>& columns, const std::vector<std::vector<Html>>& rows,
           TableLayout layout) {
  Html head;
  for (const auto& c : columns)
    head += element("th", c.numeric ? "class=\"num\"" : "", text(c.title));
  Html body;
  for (const auto& row : rows) {
    Html cells;
    for (std::size_t i = 0; i < row.size(); ++i) {
      const bool numeric = i < columns.size() && columns[i].numeric;
      cells += element("td", numeric ? "class=\"num\"" : "", row[i]);
    }
    body += element("tr", "", cells);
  }
  const std::string_view classes =
      layout.may_break ? (layout.full_width ? "class=\"long\"" : "class=\"long narrow\"")
                       : (layout.full_width ? "" : "class=\"narrow\"");
  return element("table", classes,
                 element("thead", "", element("tr", "", head)) + element("tbody", "", body));
}

Html facts(const std::vector<std::pair<std::string, Html>>& lines) {
  Html items;
  for (const auto& [name, value] : lines)
    items += element("dt", "", text(name)) + element("dd", "", value);
  return element("dl", "class=\"facts\"", items);
}

std::string document(const PageHead& head, const Html& body) {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n";
  out += "<title>" + text(head.title).markup + "</title>\n";
  out.append(kStyleOpen).append(page_style(head)).append(kStyleClose).append("\n</head>\n");
  out += "<body>\n<main>\n" + body.markup + "\n</main>\n</body>\n</html>\n";
  return out;
}

std::string content_security_policy(std::string_view html) {
  const auto open = html.find(kStyleOpen);
  const auto close = html.find(kStyleClose, open);
  std::string style_source = "'none'";
  if (open != std::string_view::npos && close != std::string_view::npos) {
    db::Sha256 hash;
    hash.update(html.substr(open + kStyleOpen.size(), close - open - kStyleOpen.size()));
    const db::Sha256::Digest digest = hash.finish();
    style_source = "'sha256-" + base64(digest) + "'";
  }
  return "default-src 'none'; style-src " + style_source +
         "; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";
}

}  // namespace hem::server::services::report
