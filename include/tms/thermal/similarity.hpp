// tms/thermal/similarity.hpp: thermal similarity scaling (MODEL.md 5, paper section 2.4.2).
//
// A numerical sample of diameter d_num stands for an experimental one of diameter d_exp. Heat diffuses
// over a time ~ L^2 / alpha and surface heating scales with area over volume, so the small sample heats
// like the large one when the surface fluxes (radiation, convection) are multiplied by
//   S_a = d_num / d_exp            (paper eq. 26)
// and the conduction by
//   S_l = (d_num / d_exp)^2        (paper eq. 27)
// with the real thermal mass (MODEL.md 1). The paper's eqs. 26-27 also carry the density ratio
// rho_num / rho_exp = S_m because MUSEN folds the mechanical mass scaling into the thermal mass; tms
// keeps the thermal mass real, so the products are identical and S_m does not appear here.
// The paper's S_a = 1.1e-3 and S_l = 1.21e-6 are d_num = 22 um, d_exp = 20 mm.
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace tms {

struct ThermalSimilarity {
  double area_scaling = 1.0;    // S_a: Radiation::Params / Convection::Params::area_scaling [-]
  double length_scaling = 1.0;  // S_l: Conduction::Params::length_scaling [-]

  // From the numerical and experimental sample diameters [m] (any unit, as long as both agree).
  static ThermalSimilarity from_diameters(double numerical_diameter, double experimental_diameter) {
    check("numerical_diameter", numerical_diameter);
    check("experimental_diameter", experimental_diameter);
    const double ratio = numerical_diameter / experimental_diameter;
    return {ratio, ratio * ratio};
  }
  // Given directly (e.g. the paper's 1.1e-3 and 1.21e-6, or a calibration). No relation is imposed.
  static ThermalSimilarity given(double area_scaling, double length_scaling) {
    check("area_scaling", area_scaling);
    check("length_scaling", length_scaling);
    return {area_scaling, length_scaling};
  }
  // No scaling: the numerical sample is the experimental one.
  static ThermalSimilarity none() { return {1.0, 1.0}; }

 private:
  static void check(const char* name, double v) {
    if (!(v > 0) || !std::isfinite(v)) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "ThermalSimilarity: %s = %g is out of range; allowed: finite and > 0", name, v);
      throw std::invalid_argument(buf);
    }
  }
};

}  // namespace tms
