#pragma once
// Lumped parameters of a hydraulic engine mount with an inertia track (Fan & Lu 2007,
// Section 2.2 and Table 1). SI units; the unit is part of every name.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hem/model/effects.hpp"

namespace hem {

struct MountParams {
  double kr_n_per_m = 0;     // main rubber in-phase dynamic stiffness
  double br_ns_per_m = 0;    // main rubber viscous damping
  double mr_kg = 0;          // lumped mass at the top (the paper sets 0)
  double Ap_m2 = 0;          // equivalent piston area of the main rubber (0: rubber-only mount)
  double Ku_n_per_m5 = 0;    // dynamic bulk stiffness of the upper chamber
  double Kl_n_per_m5 = 0;    // dynamic bulk stiffness of the lower chamber (0: free bellow)
  double Ai_m2 = 0;          // inertia track cross-section
  double li_m = 0;           // inertia track (equivalent) length
  double di_m = 0;           // inertia track hydraulic diameter, 4 Ai / wet perimeter
  double rho_kg_per_m3 = 0;  // fluid density
  double mu_pa_s = 0;        // fluid dynamic viscosity
  double Df = 1;             // modified coefficient of the local loss, xi'_d = Df xi_d (Eq. 45)
  double xi_d = 1.5;         // local loss factor, entrance 0.5 + outlet 1.0 (Section 2.2)
  Effects effects;           // what the paper's model leaves out (docs/effects.md); none by default
};

// Throws InvalidInput naming the first field that is not finite or outside its physical range
// ("Ai_m2 must be > 0, got -1": positive kr, Ku, track area, length, diameter and density;
// non-negative br, mass, Kl, viscosity, Df, xi_d, and Ap, which is 0 for a rubber-only mount),
// effects included.
void validate(const MountParams& params);

// The same check for one value by its hem-params key, for readers of partial parameter sets (a
// geometry file, a stored sample's known fields) that must refuse a bad value before anything
// completes or stores the set. Throws InvalidInput on an unknown key too.
void validate_field(std::string_view key, double value);

// The same parameters with every field optional: what a hem-params file or a geometry file
// gives. `complete()` turns it into MountParams and names every missing key.
struct PartialMountParams {
  std::optional<double> kr_n_per_m, br_ns_per_m, mr_kg, Ap_m2, Ku_n_per_m5, Kl_n_per_m5, Ai_m2,
      li_m, di_m, rho_kg_per_m3, mu_pa_s, Df, xi_d;
  Effects effects;

  // Keys that have no physical default and must be given (mr, Kl, xi_d default to 0, 0, 1.5).
  [[nodiscard]] std::vector<std::string> missing_keys() const;
  // Throws InvalidInput listing the missing keys, or the first invalid value.
  [[nodiscard]] MountParams complete() const;
  // Fields of `overrides` that are set replace those of *this.
  [[nodiscard]] PartialMountParams merged_with(const PartialMountParams& overrides) const;
};

PartialMountParams to_partial(const MountParams& params);

// The key names of hem-params v1 (docs/formats.md), in the order they are printed.
const std::vector<std::string_view>& params_keys();

// Accessors by key name, for the (de)serialisers at the edges; throw InvalidInput on an
// unknown key.
std::optional<double>& field_by_key(PartialMountParams& params, std::string_view key);
const std::optional<double>& field_by_key(const PartialMountParams& params, std::string_view key);

}  // namespace hem
