// The model's fixed points: the equivalent-linear model's curves and their crossings, Q and P
// from their closed forms where those hold.
#include "fixed_point_stages.hpp"
#include "hem/io/frf_csv.hpp"
#include "hem/model/equivalent_linear.hpp"
#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {

using namespace fixed_point_stages;

FixedPointReport predicted_fixed_points(const MountParams& params,
                                        std::span<const double> amplitudes_m, double lo_hz,
                                        double hi_hz, const FixedPointOptions& options) {
  check_options(options);
  if (!(lo_hz > 0) || !(hi_hz > lo_hz) || !std::isfinite(hi_hz)) {
    throw InvalidInput("predicted fixed points: the band must satisfy 0 < lo < hi, got " +
                       format_number(lo_hz) + " to " + format_number(hi_hz) + " Hz");
  }
  for (const double a : amplitudes_m) {
    if (!(a > 0) || !std::isfinite(a)) {
      throw InvalidInput("predicted fixed points: amplitudes must be positive and finite, got " +
                         format_number(units::m_to_mm(a)) + " mm");
    }
  }
  const EquivalentLinearModel model(params);  // throws InvalidInput for nonlinear effects
  FixedPointReport report;
  report.lo_hz = lo_hz;
  report.hi_hz = hi_hz;
  report.amplitudes_m.assign(amplitudes_m.begin(), amplitudes_m.end());
  std::sort(report.amplitudes_m.begin(), report.amplitudes_m.end());
  report.amplitudes_m.erase(
      std::unique(report.amplitudes_m.begin(), report.amplitudes_m.end(),
                  [&](double a, double b) { return same(a, b, options.same_value_rel); }),
      report.amplitudes_m.end());
  const auto& amps = report.amplitudes_m;
  check_amplitude_count(amps.size(), options, "predicted fixed points");
  if (amps.size() < 2) {
    report.message =
        "fewer than two distinct amplitudes: the model's curves have no crossings to predict";
    return report;
  }

  // The closed forms hold for the paper's model with the effects that only change its
  // parameters (folded into Kl and mr); frequency-dependent effects move the invariants.
  const TermContributions terms = contributions(params.effects);
  const bool closed_forms_hold = terms.only_paper_parameters();
  const double mr_total = params.mr_kg + terms.mass_kg;
  const bool p_closed_form = closed_forms_hold && params.br_ns_per_m == 0 && mr_total == 0;

  // Curves on a uniform grid; each change of sign refined on the model itself.
  const auto steps =
      static_cast<std::size_t>(std::ceil((hi_hz - lo_hz) / options.model_grid_step_hz));
  std::vector<double> grid(steps + 1);
  for (std::size_t i = 0; i <= steps; ++i)
    grid[i] = i == steps
                  ? hi_hz
                  : lo_hz + (hi_hz - lo_hz) * static_cast<double>(i) / static_cast<double>(steps);
  std::vector<std::vector<std::complex<double>>> curves(amps.size());
  for (std::size_t a = 0; a < amps.size(); ++a) {
    for (const double f : grid)
      curves[a].push_back(model.stiffness(f, amps[a]));
  }
  const auto q = q_point(params);
  const auto p = p_point(params);
  for (const Property property : kProperties) {
    const bool from_closed_form = (property == Property::inphase && closed_forms_hold) ||
                                  (property == Property::modulus && p_closed_form);
    for (std::size_t a = 0; a < amps.size(); ++a) {
      for (std::size_t b = a + 1; b < amps.size(); ++b) {
        if (from_closed_form) {
          const auto& at = property == Property::inphase ? q : p;
          if (at.frequency_hz < lo_hz || at.frequency_hz > hi_hz) continue;
          Crossing c;
          c.property = property;
          c.amplitude_a_m = amps[a];
          c.amplitude_b_m = amps[b];
          c.frequency_hz = at.frequency_hz;
          c.value = at.value;
          report.crossings.push_back(c);
          continue;
        }
        const auto difference = [&](double f) {
          return property_difference(property, model.stiffness(f, amps[a]),
                                     model.stiffness(f, amps[b]), f);
        };
        // Roundoff level of the difference: below it the curves are the same.
        double scale = 0;
        for (std::size_t i = 0; i < grid.size(); ++i)
          scale = std::max(scale, std::abs(property_value(property, curves[a][i], grid[i])));
        const double floor = 1e-12 * scale;
        std::optional<std::size_t> previous;
        for (std::size_t i = 0; i < grid.size(); ++i) {
          const double d = property_difference(property, curves[a][i], curves[b][i], grid[i]);
          if (std::abs(d) <= floor) continue;
          if (previous) {
            const double d_prev = property_difference(property, curves[a][*previous],
                                                      curves[b][*previous], grid[*previous]);
            if ((d > 0) != (d_prev > 0)) {
              Crossing c;
              c.property = property;
              c.amplitude_a_m = amps[a];
              c.amplitude_b_m = amps[b];
              c.frequency_hz = bracketed_root(difference, grid[*previous], grid[i]);
              const auto Ka = model.stiffness(c.frequency_hz, amps[a]);
              const auto Kb = model.stiffness(c.frequency_hz, amps[b]);
              c.value = property_value(property, Kb, c.frequency_hz) +
                        0.5 * property_difference(property, Ka, Kb, c.frequency_hz);
              const double h = 1e-6 * c.frequency_hz;
              c.slope_difference_per_hz =
                  (difference(c.frequency_hz + h) - difference(c.frequency_hz - h)) / (2 * h);
              report.crossings.push_back(c);
            }
          }
          previous = i;
        }
      }
    }
    std::vector<Crossing> of_property;
    for (const auto& c : report.crossings) {
      if (c.property == property) of_property.push_back(c);
    }
    auto clusters = cluster(std::move(of_property), options.cluster_gap_rel);
    if (from_closed_form) {
      for (auto& fp : clusters)
        fp.closed_form = true;
    }
    slot(report, property) = std::move(clusters);
  }

  std::string message = "the equivalent-linear model at " + std::to_string(amps.size()) +
                        " amplitudes (" + amplitudes_text(amps) + ") over " + format_short(lo_hz) +
                        "-" + format_short(hi_hz) + " Hz: " + counts_text(report) + ". ";
  if (closed_forms_hold) {
    message += "Q from its closed form (f = fn, k = kr + Ap^2 Ku), the same for every pair. ";
    if (q.frequency_hz < lo_hz || q.frequency_hz > hi_hz) {
      message += "fn = " + format_short(q.frequency_hz) + " Hz is outside the band. ";
    }
  } else {
    message += "Q found numerically: frequency-dependent effects make the closed form inexact. ";
  }
  if (p_closed_form) {
    message += "P from its closed form (exact for br = 0). ";
  } else {
    message +=
        "P found numerically per pair: its closed form is exact only for br = 0 and "
        "mr = 0 (it would put P at " +
        format_short(p.frequency_hz) + " Hz), so P drifts a little with the pair. ";
  }
  message +=
      "R, S and T are crossings of the model's curves per pair: their spread is the "
      "model's, not noise.";
  report.message = std::move(message);
  return report;
}

}  // namespace hem
