// tms/core/simulation_config.hpp: the run-wide settings of a Simulation (SI units) and their check.
#pragma once

#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tms/core/step_profile.hpp"  // StepProfile (Simulation::profile())
#include "tms/core/vec3.hpp"

namespace tms {

struct SimulationConfig {
  double time_step = 1e-3;         // dt [s]
  double density = 3950.0;         // true density rho [kg/m^3]: thermal mass rho V (MODEL.md 1)
  std::vector<double> material_densities;  // rho per material [kg/m^3] (tms::Materials<N>); empty: `density`
  double mass_scale = 1.0;         // S_m: mechanical mass S_m rho V (MODEL.md 1; the paper uses 1.8e19)
  double skin = 0.0;               // Verlet skin [m]; 0 = 0.25 x the largest radius; at most the largest diameter
  Vec3 gravity{};                  // body acceleration [m/s^2], on the mechanical mass
  double environment_temperature = 298.15;  // T_env [K] until set otherwise
  std::size_t guard_interval = 100;         // steps between stability checks (0: never)
  double max_step_displacement = 0.05;      // guard: largest |v| dt / R allowed
  bool check_heat_stability = true;         // refuse dt >= min C_i / sum_j G_ij (docs/heat.md)
  std::size_t profile_interval = 0;         // every this many steps, time the step's parts (StepProfile; 0: never)

  // The density of material m [kg/m^3].
  double density_of(int m) const {
    return material_densities.empty() ? density : material_densities.at(static_cast<std::size_t>(m));
  }
};

// Refuses a config with a value out of range: std::invalid_argument naming the key, the value and
// the allowed range. largest_radius: the particles' [m], for the skin's bound (0: not checked).
inline void validate(const SimulationConfig& c, double largest_radius = 0.0) {
  auto fail = [](const std::string& key, double v, const char* range) {
    std::ostringstream s;
    s << "tms::SimulationConfig: " << key << " = " << v << " is out of range; allowed: " << range;
    throw std::invalid_argument(s.str());
  };
  auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(c.time_step)) fail("time_step", c.time_step, "finite and > 0 s");
  if (!positive(c.density)) fail("density", c.density, "finite and > 0 kg/m^3");
  for (std::size_t m = 0; m < c.material_densities.size(); ++m)
    if (!positive(c.material_densities[m]))
      fail("material_densities[" + std::to_string(m) + "]", c.material_densities[m], "finite and > 0 kg/m^3");
  if (!positive(c.mass_scale)) fail("mass_scale", c.mass_scale, "finite and > 0");
  if (!(c.skin >= 0) || !std::isfinite(c.skin)) fail("skin", c.skin, ">= 0 m (0: automatic)");
  if (largest_radius > 0 && c.skin > 2.0 * largest_radius)
    fail("skin", c.skin, "at most the largest particle diameter (a wider skin lists far more pairs than touch)");
  if (!std::isfinite(c.gravity.x) || !std::isfinite(c.gravity.y) || !std::isfinite(c.gravity.z))
    fail("gravity", c.gravity.x + c.gravity.y + c.gravity.z, "finite components (m/s^2)");
  if (!positive(c.environment_temperature)) fail("environment_temperature", c.environment_temperature, "finite and > 0 K");
  if (!positive(c.max_step_displacement)) fail("max_step_displacement", c.max_step_displacement, "finite and > 0 (radii per step)");
}

}  // namespace tms
