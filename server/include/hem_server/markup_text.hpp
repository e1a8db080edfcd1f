#pragma once
// Text that a caller stored (a sample's name, notes, a file name) placed in markup hem writes:
// SVG plots and the HTML report. The server faces the network, so every such text is escaped
// here, once, the same way for both.

#include <string>
#include <string_view>

namespace hem::server {

// Text as XML 1.0 (and HTML) character data or a quoted attribute value: & < > " ' as
// references, ill-formed UTF-8 and the control characters XML does not allow even as
// references (all below U+0020 but tab, line feed and return) as U+FFFD, so that a sample named
// "a\x01b" still gives a document every parser reads.
std::string escape_markup(std::string_view raw);

}  // namespace hem::server
