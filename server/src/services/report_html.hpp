#pragma once
// The HTML of a printable report (a sample's, services/sample_report.hpp): one self-contained
// document, its style inline (A4 pages, a running header, figures and table rows never cut at a
// page edge), no script. Text that a caller stored reaches the page only through text(), which
// escapes it: markup is an Html value, and plain strings are never markup.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hem::server::services::report {

// Markup hem wrote.
struct Html {
  std::string markup;
  Html& operator+=(const Html& more) {
    markup += more.markup;
    return *this;
  }
};
inline Html operator+(Html a, const Html& b) {
  a += b;
  return a;
}

// Plain text as markup: escaped (markup_text.hpp).
Html text(std::string_view plain);
// Markup hem made itself: an SVG of render_svg (which escapes its own text).
Html trusted(std::string markup);

// <tag attributes>content</tag>; `attributes` is hem's own constant text (class="na").
Html element(std::string_view tag, std::string_view attributes, const Html& content);
// "Not available: <why>." in the style of a missing section.
Html not_available(std::string_view why);
// A section with its heading (h2) and id.
Html section(std::string_view id, std::string_view title, const Html& body);
// An SVG figure with its caption, kept on one page.
Html figure(std::string svg, std::string_view caption);

struct Column {
  std::string title;
  bool numeric = false;  // right-aligned, tabular figures
};
struct TableLayout {
  // A table that may run over pages (its head repeated on each); otherwise it moves whole to
  // the next page where it does not fit. A row never splits at a page edge.
  bool may_break = false;
  bool full_width = true;  // else as wide as its cells
};
Html table(const std::vector<Column>& columns, const std::vector<std::vector<Html>>& rows,
           TableLayout layout = {});
// Name-value lines (<dl>).
Html facts(const std::vector<std::pair<std::string, Html>>& lines);

struct PageHead {
  std::string title;          // the document's and the first page's title
  std::string running_left;   // each printed page's header, left (the sample's name)
  std::string running_right;  // ... right (hem's version, the data's date)
};
// The whole document.
std::string document(const PageHead& head, const Html& body);

// The Content-Security-Policy the document needs and no more: nothing loaded, no script, its
// one inline style allowed by its hash, no framing.
std::string content_security_policy(std::string_view html);

}  // namespace hem::server::services::report
