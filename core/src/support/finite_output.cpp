#include "hem/support/finite_output.hpp"

#include <cmath>
#include <string>

#include "hem/io/frf_csv.hpp"
#include "hem/support/error.hpp"
#include "hem/support/units.hpp"

namespace hem {
namespace {

[[noreturn]] void refuse(double amplitude_m, double frequency_hz, const std::string& what,
                         double value) {
  throw NumericalFailure("the point at " + format_number(units::m_to_mm(amplitude_m)) + " mm, " +
                         format_number(frequency_hz) + " Hz has a non-finite " + what + " (" +
                         format_number(value) + "); no result is written");
}

}  // namespace

void require_finite(std::span<const FrfPoint> points) {
  for (const auto& p : points) {
    const auto check = [&](const std::string& what, double value) {
      if (!std::isfinite(value)) refuse(p.amplitude_m, p.frequency_hz, what, value);
    };
    check("amplitude", p.amplitude_m);
    check("frequency", p.frequency_hz);
    check("k", p.stiffness_n_per_m.real());
    check("k'", p.stiffness_n_per_m.imag());
    if (p.k_uncertainty_n_per_m) check("k uncertainty", *p.k_uncertainty_n_per_m);
    if (p.k2_uncertainty_n_per_m) check("k' uncertainty", *p.k2_uncertainty_n_per_m);
    if (p.thd) check("thd", *p.thd);
    if (p.n_periods) check("n_periods", *p.n_periods);
    for (const auto& [column, value] : p.extra)
      check(column, value);
  }
}

void require_finite(std::span<const DwellSignals> dwells) {
  for (const auto& d : dwells) {
    const auto check = [&](const char* what, std::span<const double> values) {
      for (const double v : values) {
        if (!std::isfinite(v)) refuse(d.amplitude_m, d.frequency_hz, what, v);
      }
    };
    const double plan[] = {d.amplitude_m, d.frequency_hz};
    check("commanded amplitude or frequency", plan);
    check("time sample", d.time_s);
    check("displacement sample", d.displacement_m);
    check("force sample", d.force_n);
  }
}

}  // namespace hem
