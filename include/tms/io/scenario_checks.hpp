// tms/io/scenario_checks.hpp: the checks of a Scenario (tms/io/scenario.hpp) across its keys, each
// message naming the keys involved: the alumina correlations' temperature range, a skin below the
// particle radius, a sample that fits the memory and can be packed, times that are whole steps, a run of
// at least one step. Host only, no toml++. tms/io/scenario.hpp includes it, so validate_scenario() comes
// with the Scenario.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>

#include "tms/io/scenario.hpp"

namespace tms {

// The number of steps nearest to a time: outputs happen at whole steps.
inline std::size_t steps_for(double time, double dt) { return static_cast<std::size_t>(std::llround(time / dt)); }

// Whether `time` is a whole number of steps of dt (to rounding).
inline bool is_whole_steps(double time, double dt) {
  const double n = time / dt;
  return std::abs(n - std::round(n)) <= 1e-6 + 1e-12 * n;
}

// Cross-key consistency (each message names the keys involved).
inline void validate_walls(const Scenario& sc, const std::string& where);  // tms/io/scenario_walls.hpp

inline void validate_scenario(const Scenario& sc, const std::string& where) {
  validate_walls(sc, where);
  auto fail = [&](const std::string& what) { detail::scenario_fail(where, what); };
  const auto& a = sc.sample;
  using detail::format_number;
  if (a.source == "file" && a.file.empty())
    fail("[sample] source = \"file\" needs [sample] file = \"particles.csv\"");
  if (a.source == "generate") {
    if (a.diameter < 4 * a.particle_radius || a.height < 4 * a.particle_radius)
      fail("[sample] diameter = " + format_number(a.diameter) + " m and height = " + format_number(a.height) +
           " m must each be at least 4 particle radii (particle_radius = " + format_number(a.particle_radius) + " m)");
    const double n = a.packing_fraction * 0.25 * a.diameter * a.diameter * a.height / (4.0 / 3.0 * a.particle_radius * a.particle_radius * a.particle_radius);
    if (n > limits::max_particles)
      fail("[sample] diameter, height and particle_radius give about " + format_number(std::round(n)) +
           " particles; allowed: at most " + format_number(limits::max_particles) + " (what fits the memory)");
    if (a.packing_fraction / (a.radius_scale * a.radius_scale * a.radius_scale) >= 0.64)
      fail("[sample] packing_fraction = " + format_number(a.packing_fraction) + " with radius_scale = " + format_number(a.radius_scale) +
           ": packing_fraction / radius_scale^3 must be below random close packing, 0.64 (the packing is made before the radii "
           "are scaled)");
    if (sc.time.skin >= a.particle_radius)
      fail("[time] skin = " + format_number(sc.time.skin) + " m must be below the particle radius [sample] particle_radius = " +
           format_number(a.particle_radius) + " m (a wider skin lists far more pairs than touch; 0: automatic)");
  }
  const auto& q = sc.powder2;
  if (q.volume_fraction > 0) {
    if (a.source == "file")
      fail("[powder2] volume_fraction = " + format_number(q.volume_fraction) + ": a second powder is mixed into generated "
           "bodies only ([sample] source = \"generate\"); for a read body set it to 0");
    if (a.source == "generate" && (a.diameter < 4 * q.particle_radius || a.height < 4 * q.particle_radius))
      fail("[sample] diameter and height must each be at least 4 radii of the second powder ([powder2] particle_radius = " +
           format_number(q.particle_radius) + " m)");
    if (sc.time.skin >= q.particle_radius)
      fail("[time] skin = " + format_number(sc.time.skin) + " m must be below the second powder's [powder2] particle_radius = " +
           format_number(q.particle_radius) + " m");
  }
  if (a.defect_radius_min > a.defect_radius_max)
    fail("[sample] defect_radius_min = " + format_number(a.defect_radius_min) + " m must not exceed defect_radius_max = " +
         format_number(a.defect_radius_max) + " m");
  if (sc.heat.lambda_max < sc.heat.lambda_min)
    fail("[heat] lambda_max = " + format_number(sc.heat.lambda_max) + " must be >= lambda_min = " + format_number(sc.heat.lambda_min));
  const auto& f = sc.furnace;
  if (sc.material.properties == "alumina")
    for (const auto& [key, T] : {std::pair{"initial_temperature", f.initial_temperature}, std::pair{"hold_temperature", f.hold_temperature}})
      if (T < limits::alumina_min_temperature || T > limits::alumina_max_temperature)
        fail(std::string("[furnace] ") + key + " = " + format_number(T) + " K is outside the range of the alumina correlations, [" +
             format_number(limits::alumina_min_temperature) + ", " + format_number(limits::alumina_max_temperature) +
             "] K (20 to 1500 °C, where c_p and kappa were measured); for other temperatures give [material] properties = "
             "\"constant\" with heat_capacity and conductivity");
  if (f.heating_rate > 0 && f.hold_temperature <= f.initial_temperature)
    fail("[furnace] hold_temperature = " + format_number(f.hold_temperature) + " K must be above initial_temperature = " +
         format_number(f.initial_temperature) + " K for a ramp");
  if (!(sc.total_time() > 0))
    fail("the run is empty: [furnace] hold_time and [time] end_time are both 0; set one of them > 0 s");
  if (sc.time.time_step == 0) return;  // "auto": the checks of the step follow once it is chosen
  const double dt = sc.time.time_step;
  if (!(sc.total_time() > 0))
    fail("the run is empty: [furnace] hold_time and [time] end_time are both 0; set one of them > 0 s");
  if (sc.total_time() / dt > limits::max_steps)
    fail("[time] end_time / time_step = " + format_number(sc.total_time() / dt) + " steps; allowed: at most " +
         format_number(limits::max_steps));
  // Outputs happen at whole steps: a time that is not one is refused rather than rounded.
  auto whole = [&](const std::string& key, double t) {
    if (is_whole_steps(t, dt)) return;
    auto text = [](const char* f, double v) {
      char b[32];
      std::snprintf(b, sizeof b, f, v);
      return std::string(b);
    };
    const double lo = std::max(1.0, std::floor(t / dt));
    fail(key + " = " + format_number(t) + " s is " + text("%.4g", t / dt) + " steps of [time] time_step = " + format_number(dt) +
         " s; outputs and the end happen at whole steps: use a multiple of time_step, e.g. " + text("%.6g", lo * dt) + " or " +
         text("%.6g", (lo + 1) * dt) + " s");
  };
  if (sc.time.end_time > 0) whole("[time] end_time", sc.time.end_time);
  if (steps_for(sc.total_time(), dt) < 1)
    fail("the run has no step: its length " + format_number(sc.total_time()) + " s is below [time] time_step = " + format_number(dt) + " s");
  if (sc.output.series_interval < dt)
    fail("[output] series_interval = " + format_number(sc.output.series_interval) + " s must be >= [time] time_step = " +
         format_number(dt) + " s");
  whole("[output] series_interval", sc.output.series_interval);
  if (sc.output.vtu_interval > 0) whole("[output] vtu_interval", sc.output.vtu_interval);
  if (sc.output.checkpoint_interval > 0) whole("[output] checkpoint_interval", sc.output.checkpoint_interval);
  for (double t : sc.output.profile_times) whole("[output] profile_times entry", t);
}

}  // namespace tms
