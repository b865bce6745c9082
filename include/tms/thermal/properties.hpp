// tms/thermal/properties.hpp: material property policies, c_p(T) [J/(kg K)] and kappa(T) [W/(m K)]
// with T in kelvin. Any struct with a nested Params and these two static functions satisfies
// tms::MaterialProperties, so a user can supply their own correlations.
#pragma once

#include <cmath>

#include "tms/concepts.hpp"
#include "tms/config.hpp"

namespace tms {

// Dense alumina (Al2O3), the paper's correlations (1) and (2), MODEL.md 4. They are written in °C;
// the conversion happens here, at the edge, so the rest of tms sees kelvin only.
// At 25 °C: c_p = 767 J/(kg K), kappa = 32.9 W/(m K).
struct AluminaProperties {
  struct Params {};  // the correlations have no free parameters

  static constexpr double celsius_offset = 273.15;  // [K]

  // c_p(T) = 1117 + 0.14 T - 411 exp(-0.006 T), T in °C (eq. 1)
  static TMS_HD TMS_INLINE double heat_capacity(const Params&, double temperature) {
    const double t = temperature - celsius_offset;
    return 1117.0 + 0.14 * t - 411.0 * std::exp(-0.006 * t);
  }
  // kappa(T) = 5.85 + 15360 exp(-0.002 T) / (T + 516), T in °C (eq. 2)
  static TMS_HD TMS_INLINE double conductivity(const Params&, double temperature) {
    const double t = temperature - celsius_offset;
    return 5.85 + 15360.0 * std::exp(-0.002 * t) / (t + 516.0);
  }
};

// Temperature-independent properties: what the closed-form tests use, and a quick first model.
struct ConstantProperties {
  struct Params {
    double heat_capacity = 767.0;  // c_p [J/(kg K)] (alumina at 25 °C, eq. 1)
    double conductivity = 32.9;    // kappa [W/(m K)] (alumina at 25 °C, eq. 2)
  };
  static TMS_HD TMS_INLINE double heat_capacity(const Params& p, double) { return p.heat_capacity; }
  static TMS_HD TMS_INLINE double conductivity(const Params& p, double) { return p.conductivity; }
};

static_assert(MaterialProperties<AluminaProperties>, "AluminaProperties must satisfy tms::MaterialProperties");
static_assert(MaterialProperties<ConstantProperties>, "ConstantProperties must satisfy tms::MaterialProperties");

}  // namespace tms
