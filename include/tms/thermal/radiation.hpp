// tms/thermal/radiation.hpp: radiation from the furnace to the outer particles (MODEL.md 4, paper
// eqs. 3 and 4). A particle mechanism; it acts only on particles flagged tms::flag::outer.
//
//   Q = eps sigma S_a A_p (T_env^4 - T^4),   A_p = pi R^2 (eq. 4: the projected area)   [W]
//
// The furnace cavity is a black body; SI sigma (MUSEN's cgs value and its missing sigma are bugs the
// model notes, MODEL.md 4).
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/core/particles.hpp"

namespace tms {

struct Radiation {
  struct Params {
    double emissivity = 0.8;                  // eps [-]
    double stefan_boltzmann = 5.670374419e-8;  // sigma [W/(m^2 K^4)]
    double area_scaling = 1.0;                // S_a, thermal similarity factor for surface fluxes (MODEL.md 5) [-]
  };

  // Heat flow into the particle [W] (eq. 3); 0 unless it is in the outer layer.
  static TMS_HD TMS_INLINE double heat(const Params& p, const SurfaceContext& c) {
    if (!(c.flags & flag::outer)) return 0.0;
    constexpr double pi = 3.14159265358979323846;
    const double area = pi * c.radius * c.radius;  // A_p (eq. 4)
    const double te2 = c.environment_temperature * c.environment_temperature, t2 = c.temperature * c.temperature;
    return p.emissivity * p.stefan_boltzmann * p.area_scaling * area * (te2 * te2 - t2 * t2);
  }

  // Linearised conductance to the furnace, -dQ/dT bounded above over [T, T_env]: 4 eps sigma S_a A
  // max(T, T_env)^3 [W/K]. For a stability bound that includes the surface (radiation is stiff for
  // small particles at high temperature).
  static TMS_HD TMS_INLINE double conductance(const Params& p, const SurfaceContext& c) {
    if (!(c.flags & flag::outer)) return 0.0;
    constexpr double pi = 3.14159265358979323846;
    const double t = c.temperature > c.environment_temperature ? c.temperature : c.environment_temperature;
    return 4.0 * p.emissivity * p.stefan_boltzmann * p.area_scaling * pi * c.radius * c.radius * t * t * t;
  }
};

static_assert(ParticleHeatMechanism<Radiation>, "Radiation must satisfy tms::ParticleHeatMechanism");

// Host-side check of the parameters; throws std::invalid_argument naming the offending one.
inline void validate(const Radiation::Params& p) {
  auto fail = [](const char* name, double v, const char* range) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "Radiation::Params::%s = %g is out of range; allowed: %s", name, v, range);
    throw std::invalid_argument(buf);
  };
  if (!(p.emissivity >= 0 && p.emissivity <= 1)) fail("emissivity", p.emissivity, "0 <= eps <= 1");
  if (!(p.stefan_boltzmann >= 0) || !std::isfinite(p.stefan_boltzmann))
    fail("stefan_boltzmann", p.stefan_boltzmann, "finite and >= 0 (SI: 5.670374419e-8)");
  if (!(p.area_scaling > 0) || !std::isfinite(p.area_scaling)) fail("area_scaling", p.area_scaling, "finite and > 0");
}

}  // namespace tms
