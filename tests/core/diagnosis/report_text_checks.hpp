#pragma once
// What a diagnosis report's texts must be for a person (display_quantity.hpp): no SI key and
// no C exponent in any finding, note, summary, piece of advice or detection limit; every
// realistic range low to high in the effect's display unit, the limit's side right ("below"
// for entrained air's V0, which falls as the effect grows); the fitted size in the summary the
// fitted value ± its σ. Checked on the reports the diagnosis tests make anyway (a diagnosis is
// 1-4 s of CPU: none is made for these checks alone).

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "hem/diagnosis/diagnosis.hpp"
#include "hem_test.hpp"

namespace hem::test {

// Every text of the report a person reads.
inline std::vector<std::string> report_texts(const DiagnosisReport& r) {
  std::vector<std::string> texts{r.summary};
  texts.insert(texts.end(), r.notes.begin(), r.notes.end());
  texts.insert(texts.end(), r.plan_advice.begin(), r.plan_advice.end());
  for (const auto& f : r.findings)
    texts.push_back(f.text);
  for (const auto& d : r.detection_limits)
    texts.push_back(d.text);
  for (const auto& m : r.ranking)
    texts.push_back(m.note);
  return texts;
}

// The first SI key of hem-params or of the fits in `text` ("mr_kg", "V0_m3", "cu_pa_s_per_m3",
// "tau_s"), or a C exponent ("1.4e+05"); empty when there is none. Plain string search: std::regex
// trips GCC 12's -Wmaybe-uninitialized in the sanitizer build.
inline std::string unreadable_in(const std::string& text) {
  const auto is_word = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  };
  static const std::vector<std::string> kSiSuffixes{
      "_m",        "_m2",       "_m3",      "_m5", "_kg",   "_n_per_m",
      "_n_per_m5", "_ns_per_m", "_m_per_n", "_s",  "_pa_s", "_pa_s_per_m3"};
  for (std::size_t at = text.find('_'); at != std::string::npos; at = text.find('_', at + 1)) {
    for (const auto& suffix : kSiSuffixes) {
      const std::size_t end = at + suffix.size();
      if (text.compare(at, suffix.size(), suffix) != 0 || (end < text.size() && is_word(text[end])))
        continue;
      const std::size_t space = text.rfind(' ', at);
      const std::size_t word = space == std::string::npos ? 0 : space + 1;
      return text.substr(word, end - word);
    }
  }
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  for (std::size_t i = 1; i + 2 < text.size(); ++i) {
    if ((text[i] == 'e' || text[i] == 'E') && digit(text[i - 1]) &&
        (text[i + 1] == '+' || text[i + 1] == '-') && digit(text[i + 2]))
      return text.substr(i - 1, 4);
  }
  return {};
}

// A number at `at` in `text` (strtod), `at` moved past it; nullopt where none starts there.
inline std::optional<double> number_at(const std::string& text, std::size_t& at) {
  if (at >= text.size()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str() + at, &end);
  if (end == text.c_str() + at) return std::nullopt;
  at = static_cast<std::size_t>(end - text.c_str());
  return value;
}

// Whether `text` continues with `part` at `at`, `at` moved past it.
inline bool continues_with(const std::string& text, std::size_t& at, const std::string& part) {
  if (text.compare(at, part.size(), part) != 0) return false;
  at += part.size();
  return true;
}

inline void expect_readable_report(const DiagnosisReport& r) {
  for (const auto& text : report_texts(r))
    EXPECT_EQ(unreadable_in(text), "") << "in: " << text;
  // "(realistic 9.8-49 cm³)": low to high, in the display unit (none for a pure number).
  int ranges = 0;
  for (const auto& d : r.detection_limits) {
    SCOPED_TRACE(d.text);
    EXPECT_EQ(d.text.rfind(d.effect + ": ", 0), 0u);
    if (!std::isfinite(d.limit)) continue;
    std::size_t at = d.text.find("(realistic ");
    ASSERT_NE(at, std::string::npos);
    at += std::string("(realistic ").size();
    const auto low = number_at(d.text, at);
    ASSERT_TRUE(low.has_value());
    ASSERT_TRUE(continues_with(d.text, at, "-") || continues_with(d.text, at, " to "));
    const auto high = number_at(d.text, at);
    ASSERT_TRUE(high.has_value());
    EXPECT_LE(*low, *high);
    const auto& q = d.magnitude_quantity;
    // Appended, not " " + string: GCC 12 warns (-Wstringop-overflow, falsely) on that.
    std::string unit;
    if (q.unit_display != "1") unit.append(" ").append(q.unit_display);
    EXPECT_TRUE(continues_with(d.text, at, unit + ")")) << d.text.substr(at);
    EXPECT_TRUE(contains(d.text, std::string(q.label) + (d.decreasing ? " below " : " above ")));
    ++ranges;
    if (d.effect == "entrained_air") {
      EXPECT_TRUE(d.decreasing);
      EXPECT_GT(d.realistic_low, d.realistic_high);  // the JSON's order: the effect's low end first
      EXPECT_TRUE(contains(d.text, "V0 below "));
      // Entrained air's realistic range on the paper's sample 1: 9.8-49 cm³ (effects.md).
      EXPECT_EQ(unit, " cm³");
      EXPECT_NEAR(*low, 9.8, 0.05);
      EXPECT_NEAR(*high, 49, 0.5);
    }
  }
  EXPECT_GE(ranges, 3) << "too few detection limits to check";
}

// The summary's "(fitted mr = 39.99 ± 0.05 g)" of the named model: the fitted value rounded to
// the place of σ's second digit, σ to two digits, in the parameter's display unit.
inline void expect_fitted_size_in_summary(const DiagnosisReport& r, const std::string& key,
                                          const std::string& label, const std::string& unit) {
  ASSERT_TRUE(r.extended.magnitude.has_value());
  const auto found = std::find(r.extended.fit.keys.begin(), r.extended.fit.keys.end(), key);
  ASSERT_NE(found, r.extended.fit.keys.end());
  const double sigma =
      r.extended.fit.uncertainties[static_cast<std::size_t>(found - r.extended.fit.keys.begin())];
  const double scale = r.extended.magnitude_quantity.display_scale;
  const std::string opening = "(fitted " + label + " = ";
  std::size_t at = r.summary.find(opening);
  ASSERT_NE(at, std::string::npos) << r.summary;
  at += opening.size();
  const std::size_t value_at = at;
  const auto value = number_at(r.summary, at);
  ASSERT_TRUE(value.has_value()) << r.summary;
  const std::size_t value_end = at;
  ASSERT_TRUE(continues_with(r.summary, at, " ± ")) << r.summary;
  const std::size_t sigma_at = at;
  const auto shown_sigma = number_at(r.summary, at);
  ASSERT_TRUE(shown_sigma.has_value()) << r.summary;
  const std::size_t sigma_end = at;
  ASSERT_TRUE(continues_with(r.summary, at, " " + unit + ")")) << r.summary;
  EXPECT_NEAR(*value * scale, *r.extended.magnitude, sigma / 10);
  EXPECT_NEAR(*shown_sigma * scale, sigma, 0.05 * sigma);
  // σ to two significant digits, the value to the same decimal place.
  const std::string value_text = r.summary.substr(value_at, value_end - value_at);
  const std::string sigma_text = r.summary.substr(sigma_at, sigma_end - sigma_at);
  const auto decimals = [](const std::string& t) {
    return t.find('.') == std::string::npos ? 0 : t.size() - t.find('.') - 1;
  };
  EXPECT_EQ(decimals(value_text), decimals(sigma_text)) << value_text << " ± " << sigma_text;
  const auto significant_digits = [](std::string t) {
    const bool point = t.find('.') != std::string::npos;
    std::erase(t, '.');
    t.erase(0, t.find_first_not_of('0'));
    if (!point) t.erase(t.find_last_not_of('0') + 1);
    return t.size();
  };
  EXPECT_EQ(significant_digits(sigma_text), 2u) << sigma_text;
  EXPECT_EQ(magnitude_text(r.extended),
            label + " = " + value_text + " ± " + sigma_text + " " + unit);
}

}  // namespace hem::test
