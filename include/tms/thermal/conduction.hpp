// tms/thermal/conduction.hpp: heat conduction through the neck of every contact (MODEL.md 4,
// paper eqs. 6-8). A pair mechanism: the loop over contacts adds heat_into_i to i and subtracts it
// from j, so conduction conserves heat exactly.
//
//   Q_ij = 2 r_c S_l f_res(delta) kappa_ij (T_j - T_i)        into i [W]       (eq. 6)
//   r_c  = sqrt(4 R* delta)  (= sqrt(2 R delta) for equal spheres)           (eq. 7)
//   kappa_ij = 2 kappa_i kappa_j / (kappa_i + kappa_j), each at its own particle's temperature
//   f_res: f* up to lambda_min L, linear to 1 at lambda_max L, 1 beyond      (eq. 8)
// with L the normalising length: R = 2 R* (the paper's text, default) or 2R (MUSEN).
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"

namespace tms {

// Resistivity factor f_res (eq. 8) for an overlap delta [m] and a normalising length L [m]:
// f* for delta <= lambda_min L, 1 for delta >= lambda_max L, linear in between (continuous at both
// boundaries, so which side a boundary belongs to does not matter).
TMS_HD TMS_INLINE double resistivity_factor(double overlap, double normalising_length, double minimum_factor,
                                            double lambda_min, double lambda_max) {
  const double x = overlap / normalising_length;  // delta / L
  if (x <= lambda_min) return minimum_factor;
  if (x >= lambda_max) return 1.0;
  return minimum_factor + (1.0 - minimum_factor) * (x - lambda_min) / (lambda_max - lambda_min);
}

// Harmonic-type mean conductivity of a contact, 2 k_i k_j / (k_i + k_j) [W/(m K)] (equal to k for
// one temperature; 0 if both are 0).
TMS_HD TMS_INLINE double contact_conductivity(double kappa_i, double kappa_j) {
  const double sum = kappa_i + kappa_j;
  return sum > 0 ? 2.0 * kappa_i * kappa_j / sum : 0.0;
}

struct Conduction {
  struct Params {
    double length_scaling = 1.0;          // S_l, thermal similarity factor for conduction (MODEL.md 5) [-]
    double minimum_factor = 0.18;         // f*_res, resistivity factor of green necks (eq. 8) [-]
    double lambda_min = 0.03;             // delta / L below which f_res = f* [-]
    double lambda_max = 0.05;             // delta / L above which f_res = 1 [-]
    double normalising_length_factor = 1.0;  // L = factor * R, R = 2 R*: 1 = paper's text, 2 = MUSEN [-]
  };

  // Conductance G_ij = Q_ij / (T_j - T_i) [W/K], >= 0; 0 for pairs not in contact. The core uses it
  // for the stability bound dt < min_i C_i / sum_j G_ij.
  static TMS_HD TMS_INLINE double conductance(const Params& p, const ContactGeometry& g) {
    if (!(g.overlap > 0)) return 0.0;
    const double f_res = resistivity_factor(g.overlap, p.normalising_length_factor * g.pair_radius(),
                                            p.minimum_factor, p.lambda_min, p.lambda_max);
    return 2.0 * g.neck_radius() * p.length_scaling * f_res *
           contact_conductivity(g.conductivity_i, g.conductivity_j);
  }

  // Heat flow into i [W] (eq. 6); j receives the opposite.
  static TMS_HD TMS_INLINE double heat_into_i(const Params& p, const ContactGeometry& g) {
    return conductance(p, g) * (g.temperature_j - g.temperature_i);
  }
};

static_assert(PairHeatMechanism<Conduction>, "Conduction must satisfy tms::PairHeatMechanism");

// Host-side check of the parameters; throws std::invalid_argument naming the offending one.
inline void validate(const Conduction::Params& p) {
  auto fail = [](const char* name, double v, const char* range) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "Conduction::Params::%s = %g is out of range; allowed: %s", name, v, range);
    throw std::invalid_argument(buf);
  };
  if (!(p.length_scaling > 0) || !std::isfinite(p.length_scaling))
    fail("length_scaling", p.length_scaling, "finite and > 0");
  if (!(p.minimum_factor > 0 && p.minimum_factor <= 1)) fail("minimum_factor", p.minimum_factor, "0 < f* <= 1");
  if (!(p.lambda_min >= 0) || !std::isfinite(p.lambda_min)) fail("lambda_min", p.lambda_min, "finite and >= 0");
  if (!(p.lambda_max >= p.lambda_min) || !std::isfinite(p.lambda_max))
    fail("lambda_max", p.lambda_max, "finite and >= lambda_min");
  if (!(p.normalising_length_factor > 0) || !std::isfinite(p.normalising_length_factor))
    fail("normalising_length_factor", p.normalising_length_factor, "finite and > 0 (1: R, 2: 2R)");
}

}  // namespace tms
