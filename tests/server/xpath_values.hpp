// Values of an XML document (an SVG plot, the sample report) read with xmllint's XPath (the
// plot tests parse every SVG with xmllint already). Each run of it costs some 25 ms: a test that
// reads twenty values of a page reads them in one (xpath_values).
#pragma once

#include <cstdlib>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hem_test.hpp"

namespace hem::test {

// The value of an XPath 1.0 expression over XML text, as xmllint prints it without its line
// end (a string() or count() expression gives the bare value); "" when it selects nothing.
// Elements of a default namespace (inline SVG) are reached with local-name():
// //*[local-name()='rect'].
inline std::string xml_xpath(const std::string& xml, const std::string& expression) {
  const auto path = test_dir() / "xpath.xml";
  const auto out = test_dir() / "xpath.out";
  write_file(path, xml);
  std::string quoted;  // the expression in single quotes for the shell
  for (const char c : expression)
    quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  const std::string command = "xmllint --xpath '" + quoted + "' \"" + path.string() + "\" >\"" +
                              out.string() + "\" 2>/dev/null";
  if (std::system(command.c_str()) != 0) return {};
  std::string value = read_file(out);
  if (!value.empty() && value.back() == '\n') value.pop_back();
  return value;
}

// The string value of each named XPath 1.0 expression over `xml` (concat() of them with a
// separator that none holds); "" for one that selects nothing.
inline std::map<std::string, std::string> xpath_values(
    const std::string& xml, const std::vector<std::pair<std::string, std::string>>& expressions) {
  const std::string separator = "~|~";
  std::string all = "concat(''";
  for (const auto& [name, expression] : expressions)
    all += ", string(" + expression + "), '" + separator + "'";
  const std::string joined = xml_xpath(xml, all + ")");
  std::map<std::string, std::string> values;
  std::size_t from = 0;
  for (const auto& [name, expression] : expressions) {
    const auto to = joined.find(separator, from);
    if (to == std::string::npos) break;
    values[name] = joined.substr(from, to - from);
    from = to + separator.size();
  }
  return values;
}

}  // namespace hem::test
