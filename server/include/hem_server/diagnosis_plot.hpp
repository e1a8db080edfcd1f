#pragma once
// The residual plots of a stored diagnosis (GET /api/diagnoses/{id}/plots/{k,k2}.svg and the
// sample's report): per amplitude, (model - measured) / uncertainty of one property, before (the
// paper's model, dashed, with markers) and after (the extended model); every located finding of
// that property as a shaded band of its frequencies, numbered as the report lists the findings
// (F1, F2, ...); the dwells with quality flags as crosses.

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hem/measurement/measurement.hpp"
#include "hem_server/svg_plot.hpp"

namespace hem::server {

// "F1", "F2", ...: the label of the report's findings[index], on the plots and in the lists.
std::string finding_label(std::size_t index);

// The bands of `findings` (the diagnosis JSON's, any kind) located in `property`: every finding
// with lo_hz and hi_hz whose property is `property` or not given; its amplitude's colour among
// `amplitudes_mm` (the plot's curves, in palette order), grey for another or none. A finding of
// one frequency (lo_hz == hi_hz) is a line. Findings that locate nothing are left out.
std::vector<PlotSpan> finding_spans(const nlohmann::json& findings, std::string_view property,
                                    std::span<const double> amplitudes_mm);

// `result`: a diagnosis as diagnosis_json() writes it (stored). `points`: the sample's stored
// points, whose flags mark the plotted points at their amplitude and frequency (may be empty).
// Throws NotFound when the diagnosis has no series of `property` ("k" or "k2").
PlotSpec diagnosis_residual_plot_spec(const nlohmann::json& result, std::string_view property,
                                      std::span<const FrfPoint> points);

}  // namespace hem::server
