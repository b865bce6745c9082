// fire_plan.hpp: what tms-fire derives from a scenario before the first step: the number of steps and
// the output schedule, the sample's counts and size, the similarity factors S_a and S_l, the time
// scales and stability limits; the dry run's report of it; and the heat-step check, whose advice names
// what binds (conduction through the necks, or radiation and convection at the surface).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <vector>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <tms/analysis/density.hpp>
#include <tms/concepts.hpp>
#include <tms/contact/timescales.hpp>
#include <tms/core/simulation.hpp>
#include <tms/io/particle_csv.hpp>
#include <tms/io/scenario.hpp>
#include <tms/sample/outer_layer.hpp>
#include <tms/thermal/conduction.hpp>

#include "fire_model.hpp"
#include "fire_tables.hpp"

namespace fire {

struct Plan {
  // the clock and the outputs, in steps
  double dt = 0;
  std::size_t total_steps = 0;
  std::size_t series_every = 1, vtu_every = 0, checkpoint_every = 0, csv_every = 0;  // 0: never (vtu, checkpoint: start and end)
  std::set<std::size_t> profile_steps;
  // the sample
  bool estimated = false;  // a dry run of a large generated sample: counts estimated, not generated
  std::size_t particles = 0, outer = 0, pores = 0;
  double numerical_diameter = 0;  // d_num: the scenario's diameter (generated) or the read body's
  double body_half_extent = 0;    // L, surface to centre: min(diameter, height) / 2 of the scenario's or the read body's cylinder
  tms::Scenario::ThermalScaling scaling;
  double unscaled_radius = 0, mean_radius = 0, green_overlap = 0;
  double thermal_limit = 0;  // min C_i / sum G_i at the start [s]
  std::string time_scales;   // the time-scale report (tms/contact/timescales.hpp)
};

// A dry run generates samples up to this many particles (seconds) and estimates larger ones.
inline constexpr double dry_run_generate_limit = 20000;

// The powders of a scenario as the time scales see them: [material]'s and [powder2]'s radius (a read
// sample's smallest particle for the first), density and moduli.
struct Powder {
  double radius, density, youngs_modulus, poisson_ratio;
};
// What an "auto" of `key` reads of the scenario before the run: its powders and the body's half extent L
// (body_half_extent, below). A read sample ([sample] source = "file") is read for them; an empty one refused.
struct AutoInputs {
  std::vector<Powder> powders;
  double body_half_extent = 0;
};
inline double body_half_extent(const tms::Scenario& sc, const tms::ParticleSet& green);
inline AutoInputs auto_inputs(const tms::Scenario& sc, const char* key) {
  tms::ParticleSet read;
  double radius = sc.sample.particle_radius * sc.sample.radius_scale;
  if (sc.sample.source == "file") {
    read = tms::io::read_particle_csv(sc.sample.file, sc.furnace.initial_temperature);
    if (read.size() == 0) throw tms::ScenarioError(std::string(key) + " = \"auto\": " + sc.sample.file + " holds no particle");
    radius = *std::min_element(read.radius.begin(), read.radius.end());
  }
  AutoInputs a;
  a.powders.push_back({radius, sc.material.density, sc.material.youngs_modulus, sc.material.poisson_ratio});
  if (sc.powder2.volume_fraction > 0)
    a.powders.push_back({sc.powder2.particle_radius * sc.sample.radius_scale, sc.powder2.density, sc.powder2.youngs_modulus,
                         sc.powder2.poisson_ratio});
  a.body_half_extent = body_half_extent(sc, read);
  return a;
}
// One powder's time scales at the hold temperature, at mass scaling S_m, for a body of half extent L (0: none).
inline tms::TimeScaleReport powder_time_scales(const tms::Scenario& sc, const Powder& q, double mass_scale, double L) {
  tms::TimeScaleInput in;
  in.radius = q.radius;
  in.density = q.density;
  in.mass_scale = mass_scale;
  in.time_step = 1e-9;  // a step the report accepts: the bounds are what is asked for
  in.temperature = sc.furnace.hold_temperature;
  in.green_overlap = std::max(2.0 * q.radius * (sc.sample.radius_scale - 1.0) / sc.sample.radius_scale, 1e-3 * q.radius);
  in.body_half_extent = L;
  return tms::time_scales(make_law(sc, q.youngs_modulus, q.poisson_ratio, q.youngs_modulus, q.poisson_ratio), in);
}

// [time] time_step = "auto": the step from the time scales of each powder (tms::time_step_bound: half the
// elastic limit, a twentieth of the sintering time at the start, 2 K of a ramp per step; the heat
// equation takes its own sub-steps), then the largest step below that bound on which every output time
// falls (tms::round_time_step over their common period). Sets sc.time.time_step and returns the reason.
inline std::string choose_time_step(tms::Scenario& sc) {
  tms::TimeStepBound bound{HUGE_VAL, ""};
  for (const Powder& q : auto_inputs(sc, "[time] time_step").powders) {
    const tms::TimeStepBound b =
        tms::time_step_bound(powder_time_scales(sc, q, sc.scaling.mass_scale, 0.0), tms::TimeStepRule{}, sc.furnace.heating_rate);
    if (b.value < bound.value) bound = b;
  }
  // The outputs' common period (in microseconds): every output time must be a whole number of steps.
  const auto& o = sc.output;
  std::vector<double> times{o.series_interval};
  if (o.vtu_interval > 0) times.push_back(o.vtu_interval);
  if (o.checkpoint_interval > 0) times.push_back(o.checkpoint_interval);
  if (sc.time.end_time > 0) times.push_back(sc.time.end_time);
  for (double t : o.profile_times) times.push_back(t);
  long long period = 0;
  for (double t : times) {
    const long long us = std::llround(t * 1e6);
    if (us > 0) period = std::gcd(period, us);
  }
  const double dt = tms::round_time_step(bound.value, static_cast<double>(period) * 1e-6);
  sc.time.time_step = dt;
  return "time step \"auto\": " + tms::detail::format_number(dt) + " s, below " + detail::g(bound.value) + " s (" + bound.binding +
         "), on which every output falls (their period " + detail::g(static_cast<double>(period) * 1e-6) + " s)";
}

// The clock and the output schedule (the scenario's times are whole steps: validate_scenario).
inline Plan schedule(const tms::Scenario& sc) {
  Plan p;
  const auto& o = sc.output;
  p.dt = sc.time.time_step;
  p.total_steps = tms::steps_for(sc.total_time(), p.dt);
  p.series_every = std::max<std::size_t>(1, tms::steps_for(o.series_interval, p.dt));
  p.vtu_every = o.vtu_interval > 0 ? std::max<std::size_t>(1, tms::steps_for(o.vtu_interval, p.dt)) : 0;
  p.checkpoint_every = o.checkpoint_interval > 0 ? std::max<std::size_t>(1, tms::steps_for(o.checkpoint_interval, p.dt)) : 0;
  p.csv_every = static_cast<std::size_t>(o.csv_interval);
  for (double t : o.profile_times)
    if (tms::steps_for(t, p.dt) <= p.total_steps) p.profile_steps.insert(tms::steps_for(t, p.dt));
  p.profile_steps.insert(p.total_steps);
  p.profile_steps.insert(0);
  return p;
}

// The estimated particle count of a generated sample.
inline double estimated_particles(const tms::Scenario& sc) {
  const double Rs = sc.sample.particle_radius * sc.sample.radius_scale;
  const double V = 0.25 * std::numbers::pi * sc.sample.diameter * sc.sample.diameter * sc.sample.height;
  return std::round(sc.sample.packing_fraction * V / tms::sphere_volume(Rs));
}

// d_num: a generated sample's is the scenario's diameter; a read body's that of the cylinder about the
// z axis that encloses it, measured once on the green body (a resumed run keeps it: RunState).
inline double numerical_diameter(const tms::Scenario& sc, const tms::ParticleSet& green) {
  return sc.sample.source == "generate" ? sc.sample.diameter : 2.0 * tms::bounding_cylinder(green, 0, 0).radius;
}

// L of the time-scale report's body inertia, surface to centre: min(diameter, height) / 2 of a generated
// sample's cylinder, or of the cylinder about the z axis that encloses a read body.
inline double body_half_extent(const tms::Scenario& sc, const tms::ParticleSet& green) {
  if (sc.sample.source == "generate") return 0.5 * std::min(sc.sample.diameter, sc.sample.height);
  const tms::Cylinder body = tms::bounding_cylinder(green, 0, 0);
  return 0.5 * std::min(2.0 * body.radius, body.height);
}

// [scaling] mass_scale = "auto": the largest S_m, at most the paper's 1.8e19, at which the body's inertia
// fraction (the time-scale report's (L/2R)^2 m*/c_n over the time to delta_max, at the hold temperature,
// for the powder that has the most) is at most a target: tms::body_inertia_threshold (0.1) for a body that
// starts at or above T_min (a hot start: the whole body sinters at once), firing_body_fraction for one
// that heats from below it (the heating front paces it). The fraction is proportional to S_m. Rounded down
// to two digits; sets sc.scaling.mass_scale and returns the reason.
inline const double paper_mass_scale = tms::Scenario{}.scaling.mass_scale;  // the paper's 1.8e19, the default
// The paper-size 1350 C firing at fraction 1.4 (S_m 5.7e17) was within 0.5 % of the one at 0.43 in bulk
// density at 150 s and within 0.2 % from 300 s (docs/VALIDATION.md, "The mass scaling's inertia at paper size").
inline constexpr double firing_body_fraction = 1.4;
inline std::string choose_mass_scale(tms::Scenario& sc) {
  const AutoInputs a = auto_inputs(sc, "[scaling] mass_scale");
  double fraction = 0;
  for (const Powder& q : a.powders)
    fraction = std::max(fraction, powder_time_scales(sc, q, paper_mass_scale, a.body_half_extent).body_inertial_fraction);
  const bool hot_start = sc.furnace.initial_temperature >= sc.sintering.minimum_temperature;
  const double target = hot_start ? tms::body_inertia_threshold : firing_body_fraction;
  double S = paper_mass_scale;
  if (fraction > target) {
    const double exact = paper_mass_scale * target / fraction;
    const double unit = std::pow(10.0, std::floor(std::log10(exact)) - 1.0);  // two significant digits, rounded down
    S = std::max(1.0, std::floor(exact / unit) * unit);
  }
  sc.scaling.mass_scale = S;
  using tms::detail::format_line;
  return format_line("mass scaling \"auto\": S_m = %.3g, where the body's inertia fraction is %.3g (estimated from the green "
                     "overlap; at most %.3g for %s; ",
                     S, fraction * S / paper_mass_scale, target, hot_start ? "a hot start" : "a firing from below T_min") +
         (S < paper_mass_scale ? format_line("%.3g at the paper's %.2g", fraction, paper_mass_scale)
                               : format_line("%.2g, the paper's, is the largest allowed", paper_mass_scale)) +
         "; docs/fast_firing.md, \"The mass scaling\")";
}

// The dry run's estimates for a generated sample too large to generate: counts from the packing
// fraction, the green overlap from the radius scaling, the thermal limit C/(z G) with z = 6 green
// contacts at T_0 (conduction only).
template <class Props>
Plan estimate(const tms::Scenario& sc) {
  Plan p = schedule(sc);
  p.estimated = true;
  const double R0 = sc.sample.particle_radius, Rs = R0 * sc.sample.radius_scale;
  p.particles = static_cast<std::size_t>(estimated_particles(sc));
  const tms::Cylinder c{{0, 0, 0}, 0.5 * sc.sample.diameter, sc.sample.height};
  p.outer = sc.sample.outer_layer == "paper" ? tms::outer_layer_count(c, R0) : 0;
  p.numerical_diameter = sc.sample.diameter;
  p.body_half_extent = body_half_extent(sc, {});
  p.scaling = sc.thermal_scaling(p.numerical_diameter);
  p.unscaled_radius = R0;
  p.mean_radius = Rs;
  p.green_overlap = 2.0 * Rs * (sc.sample.radius_scale - 1.0 + (sc.sample.relax_overlap > 0 ? sc.sample.relax_overlap : 1e-4)) /
                    sc.sample.radius_scale;
  const auto heat = make_heat<Props>(sc, p.scaling);
  const double T0 = sc.furnace.initial_temperature;
  const double C = sc.material.density * tms::sphere_volume(p.mean_radius) * Props::heat_capacity(heat.properties, T0);
  tms::ContactGeometry geo;
  geo.overlap = p.green_overlap;
  geo.effective_radius = 0.5 * p.mean_radius;
  geo.conductivity_i = geo.conductivity_j = Props::conductivity(heat.properties, T0);
  p.thermal_limit = C / (6.0 * tms::Conduction::conductance(heat.template mechanism<tms::Conduction>(), geo));
  return p;
}

// What the time-scale report needs.
inline tms::TimeScaleInput time_scale_input(const tms::Scenario& sc, const Plan& p) {
  tms::TimeScaleInput in;
  in.radius = p.mean_radius;
  in.density = sc.material.density;
  in.mass_scale = sc.scaling.mass_scale;
  in.time_step = p.dt;
  in.temperature = sc.furnace.hold_temperature;
  in.green_overlap = p.green_overlap;
  in.thermal_limit = std::isfinite(p.thermal_limit) ? p.thermal_limit : 0.0;
  in.heat_substeps = HeatIntegration::max_substeps;
  in.body_half_extent = p.body_half_extent;
  return in;
}

// The time scales; throws std::invalid_argument (from the report) if the step is unstable.
inline void add_time_scales(Plan& p, const tms::Scenario& sc) { p.time_scales = tms::time_scales(make_law(sc), time_scale_input(sc, p)).text; }

// What the simulation tells of the sample: its mean radius, its largest green overlap (the time-scale
// report's delta_0, at most half the radius), the heat-step limit; then the time scales, which refuse
// a step above the elastic limit (std::invalid_argument).
template <class Sim>
void measure(Plan& p, const tms::Scenario& sc, Sim& sim, const tms::ParticleSet& green) {
  for (double r : green.radius) p.mean_radius += r;
  p.mean_radius /= static_cast<double>(green.size());
  for (const auto& c : sim.contacts())
    if (c.overlap > p.green_overlap) p.green_overlap = c.overlap;
  if (!(p.green_overlap > 0)) p.green_overlap = 1e-3 * p.mean_radius;
  p.green_overlap = std::min(p.green_overlap, 0.5 * p.mean_radius);
  p.thermal_limit = sim.max_stable_heat_step();
  p.body_half_extent = body_half_extent(sc, green);
  add_time_scales(p, sc);
}

// The dry run's output: the resolved scenario, then the derived numbers as TOML comments.
inline std::string dry_run_report(const std::string& resolved, const tms::Scenario& sc, const Plan& p) {
  using detail::g;
  std::ostringstream out;
  out << resolved << "\n# ---- derived (dry run" << (p.estimated ? "; counts estimated, not generated" : "") << ") ----\n";
  out << "# particles N                " << p.particles << "\n# outer layer N_outer        " << p.outer << "\n";
  if (p.pores) out << "# pores                      " << p.pores << "\n";
  out << "# numerical diameter d_num   " << g(p.numerical_diameter) << " m\n";
  out << "# S_a                        " << g(p.scaling.area) << "\n# S_l                        " << g(p.scaling.length) << "\n";
  out << "# steps                      " << p.total_steps << " of " << g(p.dt) << " s to t = " << g(sc.total_time()) << " s\n";
  out << "# thermal limit" << (p.estimated ? " (estimate)   " : "              ") << g(p.thermal_limit)
      << (p.estimated ? " s (green, cold, z = 6)\n" : " s (min C_i / sum G_i at the start)\n");
  std::istringstream lines(p.time_scales);
  for (std::string l; std::getline(lines, l);) out << "# " << l << "\n";
  return out.str();
}

// Refuses a time step that needs more heat sub-steps than tms-fire takes (HeatIntegration: 32 of 0.9 of
// the stability limit min_i C_i / sum G_i, eq. 11), as tms::Simulation's own check would (tms-fire
// turns that one off to give this message instead), and names what binds: the surface terms alone allow
// min_i C_i / G_surface,i; where that is within a factor 2 of the limit, radiation and convection bind,
// else conduction through the necks.
template <class Heat, class Sim>
std::string heat_step_message(Sim& sim, const typename Heat::Params& heat, const tms::Scenario& sc,
                              const tms::Scenario::ThermalScaling& scaling, double environment_temperature, double limit) {
  constexpr double most = HeatIntegration::max_substeps * HeatIntegration::safety;  // sub-steps of 0.9 of the limit
  const double dt = sc.time.time_step;
  const tms::ParticleSet p = sim.particles();
  double surface = HUGE_VAL;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int m = p.material[i];
    const double rho = m == 1 ? sc.powder2.density : sc.material.density;
    const double C = rho * tms::sphere_volume(p.radius[i]) * Heat::heat_capacity(heat, m, p.temperature[i]);
    const double G =
        Heat::particle_conductance(heat, tms::SurfaceContext{p.radius[i], p.temperature[i], environment_temperature, p.flags[i]});
    if (G > 0) surface = std::min(surface, C / G);
  }
  auto num = [](double v) { return detail::fixed("%.4g", v); };
  std::string m = "time step [time] time_step = " + num(dt) + " s is too large for the heat equation at step " +
                  std::to_string(sim.step_count()) + " (t = " + num(sim.time()) +
                  " s): the explicit temperature update (eq. 11) is stable only for steps below min_i C_i / sum_j G_ij = " +
                  num(limit) + " s, and tms-fire takes at most " + std::to_string(HeatIntegration::max_substeps) +
                  " sub-steps of 0.9 of it per step (" + num(most * limit) + " s). ";
  const bool surface_binds = surface < 2.0 * limit;
  if (surface_binds)
    m += "What binds: radiation and convection at the surface of the outer particles (alone they allow " + num(surface) +
         " s; both scale with S_a, radiation with T^3 too). Use a time step below " + num(most * limit) +
         " s, or a smaller [scaling] area_scaling (S_a = " + num(scaling.area) + " now" +
         (sc.scaling.area_scaling > 0 ? "" : ", d_num/d_exp") + ").";
  else
    m += "What binds: conduction through the necks (the surface terms alone would allow " +
         (std::isfinite(surface) ? num(surface) + " s" : std::string("any step")) +
         "; conduction scales with S_l). Use a time step below " + num(most * limit) + " s, or a smaller [scaling] length_scaling" +
         " (S_l = " + num(scaling.length) + " now" + (sc.scaling.length_scaling > 0 ? "" : ", (d_num/d_exp)^2") + ").";
  return m;
}
template <class Heat, class Sim>
void check_heat_step(Sim& sim, const typename Heat::Params& heat, const tms::Scenario& sc, const tms::Scenario::ThermalScaling& scaling,
                     double environment_temperature) {
  const double limit = sim.max_stable_heat_step();
  if (sc.time.time_step <= HeatIntegration::max_substeps * HeatIntegration::safety * limit) return;
  throw tms::InstabilityError(heat_step_message<Heat>(sim, heat, sc, scaling, environment_temperature, limit));
}

}  // namespace fire
