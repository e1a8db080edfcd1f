// How small an effect these data would have named (DetectionLimit): a Fisher-information
// estimate. An effect of size s in the data moves the whitened residual vector by d(s); the
// baseline's free parameters absorb its projection on their Jacobian's columns, so a fit with the
// effect gains chi2 by about |P d(s)|^2, P the projector onto their orthogonal complement. The
// limit is the size where that gain crosses the decision rule's thresholds, found by
// interpolating log gain against log size between the effect's realistic low, middle and high
// ends (ModelTerm::add_example).
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "diagnosis_stages.hpp"
#include "hem/diagnosis/effect_candidates.hpp"
#include "hem/model/display_quantity.hpp"
#include "hem/model/model_term.hpp"
#include "hem/support/error.hpp"

namespace hem::diagnosis_stages {
namespace {

// Whitened predictions (Re, Im over each point's uncertainty), in one vector.
Eigen::VectorXd whitened(std::span<const std::complex<double>> predicted,
                         const std::vector<std::pair<double, double>>& sigmas) {
  Eigen::VectorXd v(2 * static_cast<Eigen::Index>(predicted.size()));
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    v(2 * static_cast<Eigen::Index>(i)) = predicted[i].real() / sigmas[i].first;
    v(2 * static_cast<Eigen::Index>(i) + 1) = predicted[i].imag() / sigmas[i].second;
  }
  return v;
}

// In display units, the realistic range low to high; "above" a size that grows with the
// effect, "below" one that falls as it grows (entrained air's V0).
std::string limit_text(const DetectionLimit& d) {
  const auto& q = d.magnitude_quantity;
  if (!std::isfinite(d.limit)) {
    return d.effect + ": not visible in these data even at " +
           (d.decreasing ? "a tenth of the low end" : "10 times the high end") +
           " of its realistic range (" + std::string(q.label) + " " +
           format_value(q, d.realistic_high) + ")";
  }
  return d.effect + ": " + std::string(q.label) + (d.decreasing ? " below " : " above ") +
         format_value(q, d.limit, 2) + " would have been named in these data (realistic " +
         format_range(q, d.realistic_low, d.realistic_high) + ")";
}

}  // namespace

std::vector<DetectionLimit> detection_limits(const DiagnosisInput& input, const ModelScore& base,
                                             const std::vector<FreeParameter>& base_free,
                                             const DiagnosisOptions& options) {
  const auto& points = input.points;
  const auto n_all = static_cast<double>(2 * points.size());
  std::vector<std::pair<double, double>> sigmas;
  for (const auto& p : points)
    sigmas.push_back(point_uncertainties(p, options.fit.fallback_relative_uncertainty));
  const auto prediction = [&](const MountParams& p) {
    return whitened(predict(p, points, base.correction), sigmas);
  };
  const Eigen::VectorXd at_base = prediction(base.params);

  // The baseline's Jacobian by forward differences in each parameter's own coordinate.
  Eigen::MatrixXd jacobian(at_base.size(), static_cast<Eigen::Index>(base_free.size()));
  for (std::size_t j = 0; j < base_free.size(); ++j) {
    const auto& f = base_free[j];
    MountParams p = base.params;
    double& value = f.field(p);
    const double relative = f.log_scale ? 1e-4 * std::abs(value) : 1e-4 * f.typical;
    const double step = relative == 0 ? 1e-4 : relative;
    value += step;
    jacobian.col(static_cast<Eigen::Index>(j)) = (prediction(p) - at_base) / step;
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(jacobian);
  const Eigen::MatrixXd q =
      qr.householderQ() * Eigen::MatrixXd::Identity(jacobian.rows(), jacobian.cols());
  const auto absorbed_less = [&](const Eigen::VectorXd& d) { return d - q * (q.transpose() * d); };

  // The rule's thresholds on the all-data gain in chi-square: the held-out margin and the
  // minimum held-out gain, scaled from held-out residuals to all residuals (a point is held out
  // in more than one fold), and the BIC margin with the effect's parameters.
  const double heldout_share =
      base.heldout_residuals > 0 ? static_cast<double>(base.heldout_residuals) / n_all : 1.0;
  const double heldout_threshold =
      std::max(
          options.heldout_sigmas * std::sqrt(2.0 * base.heldout_residuals),
          (1 - 1 / (options.min_heldout_gain * options.min_heldout_gain)) * base.heldout_chi2) /
      heldout_share;

  std::vector<DetectionLimit> limits;
  for (const auto& candidate : effect_candidates()) {
    if (candidate.id == "lower_chamber_compliance") continue;             // the rubber part's note
    if (model_term(candidate.id).present(base.params.effects)) continue;  // in the model already
    DetectionLimit d;
    d.effect = std::string(candidate.id);
    d.magnitude_name = std::string(candidate.magnitude_name);
    d.magnitude_quantity = candidate.magnitude_quantity;
    std::array<double, 3> size{}, gain{};
    double threshold = heldout_threshold;
    try {
      for (int level = 0; level < 3; ++level) {
        MountParams p = base.params;
        model_term(candidate.id).add_example(p, level);
        size[static_cast<std::size_t>(level)] = std::abs(candidate.magnitude(p));
        gain[static_cast<std::size_t>(level)] =
            absorbed_less(prediction(p) - at_base).squaredNorm();
        if (level == 1) {
          const auto effect_parameters = static_cast<double>(candidate.parameters(p).size());
          threshold = std::max(threshold, options.bic_margin + effect_parameters * std::log(n_all));
        }
      }
    } catch (const Error&) {
      continue;  // the model cannot take the effect on this mount: no limit to state
    }
    d.realistic_low = size[0];
    d.realistic_high = size[2];
    // log gain against log size, piecewise linear through the three ends, extended by the
    // nearest segment's slope (gain grows like size^2 for a small linear effect). A size may
    // fall as the effect grows (entrained air's V0): the limit is then an upper one.
    d.decreasing = size[2] < size[0];
    const auto crossing = [&](std::size_t a, std::size_t b) {
      double slope = std::log(gain[b] / gain[a]) / std::log(size[b] / size[a]);
      // Below the low end a small effect's gain falls at least like size^2 (its misfit is
      // linear in it); a flatter segment there is a saturated one (turbulence that is fully
      // developed at every realistic scale of a wide track) and would extrapolate to nothing.
      if (threshold < gain[a] && std::abs(slope) < 2) slope = slope < 0 ? -2 : 2;
      return size[a] * std::exp(std::log(threshold / gain[a]) / slope);
    };
    const bool grows = gain[0] > 0 && gain[1] > gain[0] && gain[2] > gain[1];
    const bool monotone = size[0] > 0 && size[1] > 0 && size[2] > 0 &&
                          (d.decreasing ? size[1] < size[0] && size[2] < size[1]
                                        : size[1] > size[0] && size[2] > size[1]);
    if (grows && monotone) {
      d.limit = threshold <= gain[1] ? crossing(0, 1) : crossing(1, 2);
      const bool beyond = d.decreasing ? !(d.limit >= size[2] / 10) : !(d.limit <= 10 * size[2]);
      if (beyond) d.limit = std::numeric_limits<double>::infinity();
      d.text = limit_text(d);
    } else if (*std::min_element(gain.begin(), gain.end()) > threshold) {
      // Its size is not one number that grows with it (a decoupler's resonance): what can be
      // said is that every realistic one would be named.
      d.limit = std::numeric_limits<double>::quiet_NaN();
      d.named_at_every_realistic_size = true;
      d.text = d.effect + ": named at every size of its realistic range in these data";
    } else {
      d.limit = std::numeric_limits<double>::quiet_NaN();
      d.text = d.effect + ": no limit (its misfit does not grow with its size in these data)";
    }
    limits.push_back(std::move(d));
  }
  return limits;
}

}  // namespace hem::diagnosis_stages
