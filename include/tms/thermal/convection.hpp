// tms/thermal/convection.hpp: free convection from the furnace air to the outer particles
// (MODEL.md 4, paper eq. 5). A particle mechanism; it acts only on particles flagged tms::flag::outer.
//
//   Q = h_c S_a A_p (T_env - T),   A_p = pi R^2 (eq. 4)   [W]
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/core/particles.hpp"

namespace tms {

struct Convection {
  struct Params {
    double heat_transfer_coefficient = 5.0;  // h_c [W/(m^2 K)] (free convection in air: 2-25)
    double area_scaling = 1.0;               // S_a, thermal similarity factor for surface fluxes (MODEL.md 5) [-]
  };

  // Heat flow into the particle [W] (eq. 5); 0 unless it is in the outer layer.
  static TMS_HD TMS_INLINE double heat(const Params& p, const SurfaceContext& c) {
    return conductance(p, c) * (c.environment_temperature - c.temperature);
  }

  // Conductance to the furnace, h_c S_a A_p [W/K] (0 for inner particles).
  static TMS_HD TMS_INLINE double conductance(const Params& p, const SurfaceContext& c) {
    if (!(c.flags & flag::outer)) return 0.0;
    constexpr double pi = 3.14159265358979323846;
    return p.heat_transfer_coefficient * p.area_scaling * pi * c.radius * c.radius;
  }
};

static_assert(ParticleHeatMechanism<Convection>, "Convection must satisfy tms::ParticleHeatMechanism");

// Host-side check of the parameters; throws std::invalid_argument naming the offending one.
inline void validate(const Convection::Params& p) {
  auto fail = [](const char* name, double v, const char* range) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "Convection::Params::%s = %g is out of range; allowed: %s", name, v, range);
    throw std::invalid_argument(buf);
  };
  if (!(p.heat_transfer_coefficient >= 0) || !std::isfinite(p.heat_transfer_coefficient))
    fail("heat_transfer_coefficient", p.heat_transfer_coefficient, "finite and >= 0");
  if (!(p.area_scaling > 0) || !std::isfinite(p.area_scaling)) fail("area_scaling", p.area_scaling, "finite and > 0");
}

}  // namespace tms
