// tms/contact/sintering.hpp: the non-isothermal Parhami-McMeeking sintering law (MODEL.md 3.2; paper
// eqs. 19-22 as MODEL.md corrects them), in the sign convention of tms/contact/geometry.hpp:
//
//   Delta_b(T_bar) = Omega (delta_b D_0b) exp(-Q_b / (R_g T_bar)) / (k_B T_bar)   [m^4 s/kg]  (19)
//   F_n = -(alpha/beta) pi R gamma_s - c_n v_n,  c_n = pi r_c^4 / (2 beta Delta_b)            (21)
//   F_t = -c_t v_t,                              c_t = eta pi R^2 r_c^2 / (2 beta Delta_b)    (22)
//
// with R = 2 R* (pair_radius), r_c = sqrt(4 R* delta), T_bar = (T_i + T_j)/2 and the translational
// relative velocity (no torque, as MUSEN). The viscous terms are stiff (m*/c_n reaches 4.5e-5 s at
// 1100 C for r_c/R = 0.8, against dt = 1e-3 s), so they are NOT put into `force`: the law returns the
// attraction in `force` and c_n, c_t as `normal_damping` / `tangential_damping`, which the integrator
// applies implicitly (tms/core/integrator.hpp). The law is stateless; as a ContactLaw on its own it
// sinters every touching pair at every temperature (TmsContact adds the regimes).
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"

namespace tms {

struct ParhamiMcMeeking {
  // Defaults: Al2O3, grain-boundary diffusion (MODEL.md 3.2; paper section 2.3.2 and Table 1).
  struct Params {
    double alpha = 4.5;                     // alpha, grain-boundary diffusion (paper text; the table swaps them)
    double beta = 4.0;                      // beta (Bouvard & McMeeking)
    double surface_energy = 1.1;            // gamma_s [J/m^2]
    double slip_viscosity = 0.01;           // eta [-] (22)
    double atomic_volume = 8.47e-30;        // Omega [m^3]
    double boundary_diffusivity = 1.3e-8;   // delta_b D_0b [m^3/s]
    double activation_energy = 4.75e5;      // Q_b [J/mol]
    double boltzmann = 1.380649e-23;        // k_B [J/K]
    double gas_constant = 8.314462618;      // R_g [J/(mol K)]
  };
  struct State {};

  static constexpr bool implicit_damping = true;

  // Delta_b (19) [m^4 s/kg] at temperature T [K]; floored at the smallest positive double so the
  // viscosities stay finite far below any sintering temperature.
  static TMS_HD TMS_INLINE double diffusion_parameter(const Params& p, double T) {
    const double d = p.atomic_volume * p.boundary_diffusivity * std::exp(-p.activation_energy / (p.gas_constant * T)) /
                     (p.boltzmann * T);
    return d > 2.2250738585072014e-308 ? d : 2.2250738585072014e-308;
  }
  // 1 / Delta_b [kg/(m^4 s)]: the form the viscosities use (one exponential, no division by a
  // vanishing number); capped at 1 / DBL_MIN, matching diffusion_parameter's floor.
  static TMS_HD TMS_INLINE double inverse_diffusion_parameter(const Params& p, double T) {
    const double d = p.boltzmann * T * std::exp(p.activation_energy / (p.gas_constant * T)) /
                     (p.atomic_volume * p.boundary_diffusivity);
    return d < 4.4942328371557898e307 ? d : 4.4942328371557898e307;
  }
  // Magnitude of the attraction (alpha/beta) pi R gamma_s [N] (21).
  static TMS_HD TMS_INLINE double attraction(const Params& p, double pair_radius) {
    return p.alpha / p.beta * std::numbers::pi * pair_radius * p.surface_energy;
  }
  // c_n = pi r_c^4 / (2 beta Delta_b) [kg/s] (21).
  static TMS_HD TMS_INLINE double normal_viscosity(const Params& p, double neck_radius, double diffusion) {
    const double rc2 = neck_radius * neck_radius;
    return std::numbers::pi * rc2 * rc2 / (2.0 * p.beta * diffusion);
  }
  // c_t = eta pi R^2 r_c^2 / (2 beta Delta_b) [kg/s] (22, R^2 form).
  static TMS_HD TMS_INLINE double tangential_viscosity(const Params& p, double pair_radius, double neck_radius,
                                                       double diffusion) {
    return p.slip_viscosity * std::numbers::pi * pair_radius * pair_radius * neck_radius * neck_radius /
           (2.0 * p.beta * diffusion);
  }
  // Quasi-static approach rate of two free spheres, d delta/dt = alpha gamma_s Delta_b / (2 R delta^2)
  // (attraction = c_n (-v_n), MODEL.md 3.2) [m/s], for equal spheres (R = 2 R*).
  static TMS_HD TMS_INLINE double free_pair_approach_rate(const Params& p, double pair_radius, double overlap,
                                                          double temperature) {
    return p.alpha * p.surface_energy * diffusion_parameter(p, temperature) /
           (2.0 * pair_radius * overlap * overlap);
  }

  // The policy form used by TmsContact: attraction in `force`, viscosities as implicit damping.
  // Zero for pairs not in contact.
  static TMS_HD TMS_INLINE ContactForce eval(const Params& p, const ContactGeometry& g) {
    ContactForce out;
    if (!(g.overlap > 0.0)) return out;
    const double R = g.pair_radius();
    const double rc2 = g.neck_radius_squared();
    // c_n and c_t (21, 22) as normal_viscosity and tangential_viscosity write them, sharing 1 / (2 beta Delta_b).
    const double scale = std::numbers::pi / (2.0 * p.beta) * inverse_diffusion_parameter(p, g.mean_temperature());
    out.force = -attraction(p, R) * g.normal;
    out.normal_damping = scale * rc2 * rc2;
    out.tangential_damping = scale * p.slip_viscosity * R * R * rc2;
    return out;
  }

  // The ContactLaw form (sintering always on).
  static TMS_HD TMS_INLINE State initial_state(const Params&, const ContactGeometry&, bool) { return {}; }
  static TMS_HD TMS_INLINE ContactForce eval(const Params& p, const ContactGeometry& g, State&) { return eval(p, g); }
};

// Host-side check; throws std::invalid_argument naming the parameter, its value and the allowed range.
inline void validate(const ParhamiMcMeeking::Params& p) {
  auto check = [](bool ok, const char* name, double v, const char* range) {
    if (!ok)
      throw std::invalid_argument(std::string("tms::ParhamiMcMeeking::Params::") + name + " = " + std::to_string(v) +
                                  " is out of range; allowed: " + range);
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  check(positive(p.alpha), "alpha", p.alpha, "finite and > 0 (9/2: grain-boundary diffusion)");
  check(positive(p.beta), "beta", p.beta, "finite and > 0 (default 4)");
  check(p.surface_energy >= 0.0 && std::isfinite(p.surface_energy), "surface_energy", p.surface_energy,
        "finite and >= 0 J/m^2");
  check(p.slip_viscosity >= 0.0 && std::isfinite(p.slip_viscosity), "slip_viscosity", p.slip_viscosity,
        "finite and >= 0 (typically 0..0.1)");
  check(positive(p.atomic_volume), "atomic_volume", p.atomic_volume, "finite and > 0 m^3");
  check(positive(p.boundary_diffusivity), "boundary_diffusivity", p.boundary_diffusivity, "finite and > 0 m^3/s");
  check(p.activation_energy >= 0.0 && std::isfinite(p.activation_energy), "activation_energy", p.activation_energy,
        "finite and >= 0 J/mol");
  check(positive(p.boltzmann), "boltzmann", p.boltzmann, "finite and > 0 J/K");
  check(positive(p.gas_constant), "gas_constant", p.gas_constant, "finite and > 0 J/(mol K)");
}

}  // namespace tms
