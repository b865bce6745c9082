// tms/contact/timescales.hpp: the start-of-run report of a TMS run's time scales (MODEL.md 3.2),
// host only. For equal spheres of radius R, mechanical pair mass m* = S_m rho 4/3 pi R^3 / 2:
//
//   Hertz contact period     pi sqrt(m*/S_n), S_n = 2 E* sqrt(R* delta) (tangent stiffness), at the
//                            green overlap and at delta_max; tangential pi sqrt(m_t/S_t), m_t = m*/3.5
//                            (translation plus rotation of both spheres), S_t = 8 G* sqrt(R* delta)
//   elastic step limit       (2/omega)(sqrt(1+zeta^2) - zeta), omega = sqrt(z) x the stiffest pair
//                            frequency (Gershgorin bound over z contacts), zeta = damping factor / 2:
//                            leapfrog with explicit damping is unstable beyond it
//   viscous relaxation       m*/c_n at r_c/R = max (0.8) and at the green neck, at the hold temperature
//                            and at T_min (where Delta_b is smallest and c_n largest)
//   explicit viscous limit   2 m*/(z c_n) at r_c/R = max, T_min: binding only if the integrator treats
//                            c_n explicitly (tms integrates it implicitly, tms/core/integrator.hpp)
//   sintering time           delta_0 / (d delta/dt) at the start, and the time from delta_0 to delta_max,
//                            from the free-pair law delta^3 = delta_0^3 + 3 alpha gamma_s Delta_b t/(2R)
//   inertia                  the lag ~ m*/c_n(green) against the time to delta_max, and the Henrich et
//                            al. bound m <= 8.6e-11 R^8 / (gamma_s Delta_b^2) (MODEL.md 3.2, dimensional)
//   body inertia             (L/2R)^2 m*/c_n(green), L the distance from the body's surface to its centre:
//                            a free body's contraction starts at its surface and reaches the interior by
//                            momentum diffusion through the dashpot network (diffusivity ~ c_n (2R)^2/m*),
//                            so the lag grows with the square of the body's size in particles. Against the
//                            time to delta_max: negligible below 0.1 (measured: docs/sintering.md, "Inertia")
//
// time_scales() returns the numbers and a formatted multi-line text, and throws std::invalid_argument
// with the numbers when the step is unstable (elastic limit, thermal limit if given, or the viscous limit
// if the viscosity is explicit). time_scales_of(simulation, T) fills the input from a Simulation.
#pragma once

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tms/contact/tms_law.hpp"
#include "tms/core/particles.hpp"

namespace tms {

struct TimeScaleInput {
  double radius = 0;               // particle radius R [m] (equal spheres)
  double density = 3950.0;         // true density rho [kg/m^3]
  double mass_scale = 1.0;         // S_m (MODEL.md 1)
  double time_step = 1e-3;         // dt [s]
  double temperature = 0;          // hold (highest) sintering temperature [K]
  double green_overlap = 0;        // delta_0 of the green contacts [m] (e.g. their largest overlap)
  double thermal_limit = 0;        // stable heat step min C_i / sum G_ij [s]; 0: not given
  double max_coordination = 12;    // z in the packing bounds (12: dense packing of equal spheres)
  bool implicit_viscosity = true;  // the integrator treats c_n, c_t implicitly (tms does)
  double body_half_extent = 0;     // L: the distance from the body's surface to its centre [m] (a cylinder:
                                   // min(diameter, height) / 2); 0: not given (no body-inertia estimate)
  std::size_t heat_substeps = 0;   // heat on its own clock (tms::HeatSubsteps): at most this many sub-steps per
                                   // step of at most 0.9 of the thermal limit; 0: the explicit update (dt below it)
};

struct TimeScaleReport {
  double effective_mass = 0;                 // m* [kg]
  double max_overlap = 0;                    // delta_max [m]
  double contact_period_green = 0;           // pi sqrt(m*/S_n(delta_0)) [s]
  double contact_period = 0;                 // pi sqrt(m*/S_n(delta_max)) [s]
  double tangential_period = 0;              // pi sqrt(m_t/S_t(delta_max)) [s]
  double elastic_step_limit = 0;             // [s]
  double viscous_relaxation_green = 0;       // m*/c_n, green neck, hold temperature [s]
  double viscous_relaxation_max_neck = 0;    // m*/c_n, r_c/R = max, hold temperature [s]
  double viscous_relaxation_minimum_temperature = 0;  // m*/c_n, r_c/R = max, T_min [s]
  double explicit_viscous_limit = 0;         // 2 m*/(z c_n), r_c/R = max, T_min [s]
  double sintering_time = 0;                 // delta_0 / (d delta/dt) at the start [s]
  double time_to_max_overlap = 0;            // delta_0 -> delta_max, free pair [s]; 0 if delta_0 >= delta_max
  double inertial_lag_fraction = 0;          // viscous_relaxation_green / time_to_max_overlap (0 if that is 0)
  double henrich_mass_limit = 0;             // 8.6e-11 R^8 / (gamma_s Delta_b^2) [kg]
  double henrich_mass_scale_limit = 0;       // the same as a limit on S_m
  bool henrich_satisfied = false;            // S_m m <= henrich_mass_limit
  bool inertia_negligible = false;           // lag below 5 % of the time to delta_max (true once at delta_max)
  double body_inertial_time = 0;             // (L/2R)^2 m*/c_n(green) [s]; 0 if L is not given
  double body_inertial_fraction = 0;         // body_inertial_time / time_to_max_overlap (0 if either is 0)
  bool body_inertia_negligible = true;       // fraction below body_inertia_threshold (true if not given)
  double body_mass_scale_limit = 0;          // the S_m at which the fraction is the threshold (0 if not given)
  bool at_max_overlap = false;               // delta_0 >= delta_max: a resumed run whose largest contact is there
  double thermal_limit = 0;                  // as given (0: not given) [s]
  double time_step = 0;                      // dt [s]
  std::string text;                          // the report, one quantity a line
};

// The body-inertia fraction below which its lag is negligible: measured on isothermal bodies of 3, 6 and
// 9 um at 1350 °C (their densification at 50 s against the lightest mass scaling's), fractions 0.008-0.08
// lag by under 0.5 %, 0.32 by 4 %, 0.72-0.80 by 14-16 %, 3.2 by 55 %, 7.2 by 71 % (docs/sintering.md, "Inertia").
inline constexpr double body_inertia_threshold = 0.1;

namespace detail {
template <class... A>
std::string format_line(const char* fmt, A... args) {
  char buf[400];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}
}  // namespace detail

// The time scales of a run of TmsContact<> (Hertz-Mindlin, Parhami-McMeeking, Hertz repulsion,
// temperature selector) on equal spheres; throws std::invalid_argument if the step is unstable.
inline TimeScaleReport time_scales(const TmsContact<>::Params& law, const TimeScaleInput& in) {
  auto need = [](bool ok, const char* name, double v, const char* range) {
    if (!ok)
      throw std::invalid_argument(std::string("tms::time_scales: ") + name + " = " + std::to_string(v) +
                                  " is out of range; allowed: " + range);
  };
  need(in.radius > 0 && std::isfinite(in.radius), "radius", in.radius, "finite and > 0 m");
  need(in.density > 0 && std::isfinite(in.density), "density", in.density, "finite and > 0 kg/m^3");
  need(in.mass_scale > 0 && std::isfinite(in.mass_scale), "mass_scale", in.mass_scale, "finite and > 0");
  need(in.time_step > 0 && std::isfinite(in.time_step), "time_step", in.time_step, "finite and > 0 s");
  need(in.temperature > 0 && std::isfinite(in.temperature), "temperature", in.temperature, "finite and > 0 K");
  need(in.green_overlap > 0 && in.green_overlap < in.radius, "green_overlap", in.green_overlap, "0 < delta_0 < R");
  need(in.thermal_limit >= 0, "thermal_limit", in.thermal_limit, ">= 0 s (0: not given)");
  need(in.max_coordination >= 1, "max_coordination", in.max_coordination, ">= 1");
  need(in.body_half_extent >= 0 && std::isfinite(in.body_half_extent), "body_half_extent", in.body_half_extent,
       "finite and >= 0 m (0: not given)");

  using PM = ParhamiMcMeeking;
  const double pi = std::numbers::pi;
  const double R = in.radius, R_eff = 0.5 * R;  // equal spheres: R* = R/2, pair radius 2R* = R
  const double real_mass = in.density * 4.0 / 3.0 * pi * R * R * R;
  const double m = in.mass_scale * real_mass, m_eff = 0.5 * m;
  const double E = law.elastic.effective_youngs_modulus, G = law.elastic.effective_shear_modulus;
  const double ratio = law.repulsion.max_neck_ratio;
  const double d0 = in.green_overlap, dmax = ratio * ratio * R_eff;
  const double T = in.temperature, Tmin = law.selector.minimum_temperature;
  const double z = in.max_coordination;

  TimeScaleReport r;
  r.effective_mass = m_eff;
  r.max_overlap = dmax;
  r.time_step = in.time_step;
  r.thermal_limit = in.thermal_limit;
  const double Sn0 = 2.0 * E * std::sqrt(R_eff * d0), Sn = 2.0 * E * std::sqrt(R_eff * dmax);
  const double St = 8.0 * G * std::sqrt(R_eff * dmax);
  r.contact_period_green = pi * std::sqrt(m_eff / Sn0);
  r.contact_period = pi * std::sqrt(m_eff / Sn);
  r.tangential_period = pi * std::sqrt(m_eff / 3.5 / St);
  const double omega = std::sqrt(z * std::fmax(Sn / m_eff, 3.5 * St / m_eff));
  const double zeta = 0.5 * law.elastic.damping_factor;
  r.elastic_step_limit = 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);

  const double rc0 = std::sqrt(4.0 * R_eff * d0), rcmax = ratio * R;
  const double D = PM::diffusion_parameter(law.sintering, T), Dmin = PM::diffusion_parameter(law.sintering, Tmin);
  r.viscous_relaxation_green = m_eff / PM::normal_viscosity(law.sintering, rc0, D);
  r.viscous_relaxation_max_neck = m_eff / PM::normal_viscosity(law.sintering, rcmax, D);
  r.viscous_relaxation_minimum_temperature = m_eff / PM::normal_viscosity(law.sintering, rcmax, Dmin);
  r.explicit_viscous_limit = 2.0 * r.viscous_relaxation_minimum_temperature / z;

  const double rate_constant = law.sintering.alpha * law.sintering.surface_energy * D / (2.0 * R);  // delta^2 d delta/dt
  r.sintering_time = d0 * d0 * d0 / rate_constant;
  // A resumed run passes its largest overlap now as delta_0, which can be at delta_max already: then
  // no time is left to reach it, and no lag to compare with one.
  r.at_max_overlap = d0 >= dmax;
  r.time_to_max_overlap = r.at_max_overlap ? 0.0 : (dmax * dmax * dmax - d0 * d0 * d0) / (3.0 * rate_constant);
  r.inertial_lag_fraction = r.at_max_overlap ? 0.0 : r.viscous_relaxation_green / r.time_to_max_overlap;
  r.inertia_negligible = r.inertial_lag_fraction < 0.05;
  if (in.body_half_extent > 0) {
    const double n = in.body_half_extent / (2.0 * R);  // the body's half extent in particle diameters
    r.body_inertial_time = n * n * r.viscous_relaxation_green;
    r.body_inertial_fraction = r.at_max_overlap ? 0.0 : r.body_inertial_time / r.time_to_max_overlap;
    r.body_inertia_negligible = r.body_inertial_fraction < body_inertia_threshold;
    r.body_mass_scale_limit =
        r.body_inertial_fraction > 0 ? in.mass_scale * body_inertia_threshold / r.body_inertial_fraction : 0.0;
  }
  r.henrich_mass_limit = 8.6e-11 * std::pow(R, 8) / (law.sintering.surface_energy * D * D);
  r.henrich_mass_scale_limit = r.henrich_mass_limit / real_mass;
  r.henrich_satisfied = m <= r.henrich_mass_limit;

  const double dt = in.time_step;
  std::string& t = r.text;
  t += detail::format_line("TMS time scales: R = %.4g m, S_m = %.3g, m* = %.4g kg, T = %.2f K\n", R, in.mass_scale,
                           m_eff, T);
  t += detail::format_line("  time step dt                       %.4g s\n", dt);
  t += detail::format_line("  Hertz contact period               %.4g s at delta_0 (delta_0/R = %.4f), %.4g s at delta_max\n",
                           r.contact_period_green, d0 / R, r.contact_period);
  t += detail::format_line("  tangential contact period          %.4g s at delta_max (with rotation)\n",
                           r.tangential_period);
  t += detail::format_line("  elastic step limit (z = %2.0f)      %.4g s: dt is %.3g of it\n", z, r.elastic_step_limit,
                           dt / r.elastic_step_limit);
  t += detail::format_line("  viscous relaxation m*/c_n          %.4g s green neck, %.4g s at r_c/R = %.2f\n",
                           r.viscous_relaxation_green, r.viscous_relaxation_max_neck, ratio);
  t += detail::format_line("  ... at T_min = %.2f K, r_c/R = %.2f  %.4g s (explicit limit 2 m*/(z c_n) = %.4g s)\n",
                           Tmin, ratio, r.viscous_relaxation_minimum_temperature, r.explicit_viscous_limit);
  t += in.implicit_viscosity ? "  viscosity integrated implicitly: stable for any c_n\n"
                             : "  viscosity integrated explicitly: dt must stay below the explicit limit\n";
  if (in.thermal_limit > 0 && in.heat_substeps > 0)
    t += detail::format_line("  thermal limit min C_i/sum G_ij     %.4g s: dt is %.3g of it: %.0f heat sub-step(s) now (at most %zu)\n",
                             in.thermal_limit, dt / in.thermal_limit, std::fmax(1.0, std::ceil(dt / (0.9 * in.thermal_limit))),
                             in.heat_substeps);
  else if (in.thermal_limit > 0)
    t += detail::format_line("  thermal limit min C_i/sum G_ij     %.4g s: dt is %.3g of it\n", in.thermal_limit,
                             dt / in.thermal_limit);
  else
    t += "  thermal limit                      not given\n";
  if (r.at_max_overlap) {
    t += detail::format_line("  sintering time delta/(d delta/dt)  %.4g s at the start; the largest contact is at delta_max "
                             "already (delta_0/R = %.4f >= %.4f)\n",
                             r.sintering_time, d0 / R, dmax / R);
    t += detail::format_line("  pair inertia: lag ~ m*/c_n(delta_0) = %.3g s; no time to delta_max left to compare it with\n",
                             r.viscous_relaxation_green);
  } else {
    t += detail::format_line("  sintering time delta/(d delta/dt)  %.4g s at the start; %.4g s from delta_0 to delta_max\n",
                             r.sintering_time, r.time_to_max_overlap);
    t += detail::format_line("  pair inertia: lag ~ m*/c_n(delta_0) = %.3g s = %.3g %% of the time to delta_max: %s\n",
                             r.viscous_relaxation_green, 100.0 * r.inertial_lag_fraction,
                             r.inertia_negligible ? "negligible" : "NOT negligible (lower S_m)");
  }
  if (in.body_half_extent > 0 && !r.at_max_overlap) {
    t += detail::format_line("  body inertia: (L/2R)^2 m*/c_n = %.3g s (L = %.3g m, %.1f particle diameters) = %.3g of the time "
                             "to delta_max: ",
                             r.body_inertial_time, in.body_half_extent, in.body_half_extent / (2.0 * R),
                             r.body_inertial_fraction);
    t += r.body_inertia_negligible
             ? std::string("negligible\n")
             : detail::format_line("NOT negligible where the whole body sinters at once (a hot start, a hold): its interior "
                                   "lags; S_m <= %.2g makes it so (the elastic step falls as sqrt(S_m)); a firing paced by "
                                   "its heating feels less, not nothing: at 43 the paper-size 1350 C firing lagged 25 "
                                   "points of density at 350 s, at 1.4 under 0.5 %% against 0.43 (docs/VALIDATION.md)\n",
                                   r.body_mass_scale_limit);
  }
  t += detail::format_line("  Henrich bound m <= 8.6e-11 R^8/(gamma_s Delta_b^2) = %.3g kg, i.e. S_m <= %.3g: %s\n",
                           r.henrich_mass_limit, r.henrich_mass_scale_limit,
                           r.henrich_satisfied ? "met" : "violated (the lag above is what it costs)");

  auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("tms::time_scales: time step dt = " + detail::format_line("%.4g", dt) +
                                " s is unstable: " + why + "\n" + t);
  };
  if (dt > r.elastic_step_limit)
    refuse(detail::format_line("above the elastic limit %.4g s (Hertz contact period %.4g s, tangential %.4g s); "
                               "use dt < %.4g s or a larger mass scale",
                               r.elastic_step_limit, r.contact_period, r.tangential_period, r.elastic_step_limit));
  if (in.thermal_limit > 0 && in.heat_substeps == 0 && dt >= in.thermal_limit)
    refuse(detail::format_line("not below the thermal limit %.4g s (explicit heat update, eq. 11); use dt < %.4g s",
                               in.thermal_limit, 0.9 * in.thermal_limit));
  if (in.thermal_limit > 0 && in.heat_substeps > 0 && dt > 0.9 * in.thermal_limit * static_cast<double>(in.heat_substeps))
    refuse(detail::format_line("it needs %.0f heat sub-steps of 0.9 of the thermal limit %.4g s, above the %zu allowed; "
                               "use dt < %.4g s",
                               std::ceil(dt / (0.9 * in.thermal_limit)), in.thermal_limit, in.heat_substeps,
                               0.9 * in.thermal_limit * static_cast<double>(in.heat_substeps)));
  if (!in.implicit_viscosity && dt > r.explicit_viscous_limit)
    refuse(detail::format_line("above the explicit viscous limit %.4g s (m*/c_n = %.4g s at T_min, r_c/R = %.2f); "
                               "integrate the viscosity implicitly",
                               r.explicit_viscous_limit, r.viscous_relaxation_minimum_temperature, ratio));
  return r;
}

// ---- the step chosen from the time scales ("auto") -------------------------------------------
// dt at most: elastic_fraction x the elastic step limit (the leapfrog's, at delta_max and z = 12: it
// holds for the whole run); sintering_fraction x the sintering time delta/(d delta/dt) at the start and
// the hold temperature (the fastest neck growth of the run); furnace_change / the heating rate (a ramp
// moves the furnace at most that much per step). The heat equation is not a bound: it takes as many
// sub-steps as its stability needs (tms::HeatSubsteps), recomputed every step. docs/VALIDATION.md has
// the accuracy study behind the defaults.
struct TimeStepRule {
  double elastic_fraction = 0.5;
  double sintering_fraction = 0.05;
  double furnace_change = 2.0;  // [K per step]
};

struct TimeStepBound {
  double value = 0;     // the largest step the rule allows [s]
  std::string binding;  // which bound it is, with its numbers
};

inline TimeStepBound time_step_bound(const TimeScaleReport& r, const TimeStepRule& rule, double heating_rate = 0) {
  TimeStepBound b{rule.elastic_fraction * r.elastic_step_limit,
                  detail::format_line("%.3g of the elastic step limit %.4g s", rule.elastic_fraction, r.elastic_step_limit)};
  const double sintering = rule.sintering_fraction * r.sintering_time;
  if (sintering < b.value)
    b = {sintering, detail::format_line("%.3g of the sintering time %.4g s at the start", rule.sintering_fraction, r.sintering_time)};
  if (heating_rate > 0 && rule.furnace_change / heating_rate < b.value)
    b = {rule.furnace_change / heating_rate,
         detail::format_line("%.3g K of the furnace ramp (%.4g K/s) per step", rule.furnace_change, heating_rate)};
  return b;
}

// The largest step <= bound that divides `period` [s] into a number of steps of the form 2^a 5^b (so
// that every output time, a multiple of the period, falls on a whole step and dt reads as a decimal);
// without a period (0), the bound rounded down to 1, 2 or 5 x 10^k.
inline double round_time_step(double bound, double period = 0) {
  if (!(bound > 0) || !std::isfinite(bound))
    throw std::invalid_argument("tms::round_time_step: bound = " + std::to_string(bound) + " s; allowed: finite and > 0");
  if (period > 0) {
    double best = 0;
    for (double two = 1; two <= 1e12; two *= 2)
      for (double k = two; k <= 1e12; k *= 5)
        if (period / k <= bound && (best == 0 || k < period / best)) best = period / k;
    return best;
  }
  const double decade = std::pow(10.0, std::floor(std::log10(bound)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= bound) return m * decade;
  return decade;
}

// The same report for a Simulation running TmsContact<> (host): the smallest radius (the most
// restrictive), the run's density, S_m and dt, the largest overlap of the contacts present now as the
// green overlap, the heat step limit of its heat model (none if it has no pair mechanism), whether it
// integrates the viscosity implicitly, and as the body's half extent L half the smallest side of the
// spheres' bounding box. `temperature` is the hold (highest) sintering temperature.
template <class Sim>
  requires std::same_as<typename Sim::law_type, TmsContact<>>
TimeScaleReport time_scales_of(Sim& sim, double temperature, double max_coordination = 12) {
  const ParticleSet p = sim.particles();
  if (p.size() == 0) throw std::invalid_argument("tms::time_scales_of: the simulation has no particles");
  TimeScaleInput in;
  in.radius = p.radius[0];
  for (double r : p.radius) in.radius = std::fmin(in.radius, r);
  const ParticleBox box = bounding_box(p);
  const Vec3 side = box.upper - box.lower;
  in.body_half_extent = 0.5 * std::fmin(side.x, std::fmin(side.y, side.z));
  in.density = sim.config().density;
  in.mass_scale = sim.config().mass_scale;
  in.time_step = sim.time_step();
  in.temperature = temperature;
  for (const auto& c : sim.contacts())
    if (c.active && c.overlap > in.green_overlap) in.green_overlap = c.overlap;
  if (!(in.green_overlap > 0)) in.green_overlap = 1e-3 * in.radius;  // no contact yet: a touching pair
  const double heat_limit = sim.max_stable_heat_step();
  in.thermal_limit = std::isfinite(heat_limit) ? heat_limit : 0.0;
  in.max_coordination = max_coordination;
  in.implicit_viscosity = Sim::implicit;
  if constexpr (Sim::heat_substepped) in.heat_substeps = Sim::heat_integration_type::max_substeps;
  return time_scales(sim.law_params(), in);
}

}  // namespace tms
