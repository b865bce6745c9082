// tms-custom-model: a model composed outside the library (custom_model.hpp) and run as a user would,
// against the installed package. A damp powder (capillary bridges, rolling resistance) heated in its
// volume, with conduction between the particles and no loss at the surface: the mean temperature must
// rise at q/(rho c_p) (q the power density), and the bridges must pull the packing together (more
// contacts than at the start). Exits 1 if either fails.
#include <cmath>
#include <cstdio>

#include <tms/backend/openmp.hpp>  // or <tms/backend/cuda.hpp> and tms::Cuda under nvcc
#include <tms/tms.hpp>

#include "custom_model.hpp"

int main() {
  using Law = custom::CapillaryBridge<>;  // Hertz-Mindlin inside
  using Heat = tms::Heat<tms::ConstantProperties, tms::Conduction, custom::VolumetricHeating>;
  using Simulation = tms::Simulation<tms::OpenMP, Law, Heat>;

  // 500 glass beads of 50 um radius, loosely packed (the packing's own overlaps are the green contacts).
  tms::PackingSpec packing;
  packing.radius = 50e-6;
  packing.radius_scale = 1.0;
  packing.packing_fraction = 0.55;
  packing.container = tms::cylinder_for(500, packing.radius, packing.packing_fraction);
  const tms::ParticleSet beads = tms::generate_packing(tms::OpenMP{}, packing);

  Law::Params law;
  law.elastic = tms::HertzMindlin::make(6.3e10, 0.22, 0.5, 0.3);  // soda-lime glass
  law.bridge_volume = 1e-3 * 4.0 / 3.0 * 3.14159265358979323846 * std::pow(packing.radius, 3);  // 0.1 % of a bead
  law.rolling_viscosity = 1e-7;  // [N m s]
  Heat::Params heat;
  heat.properties = {840.0, 1.0};  // glass: c_p [J/(kg K)], kappa [W/(m K)]
  const double power_density = 1e7;  // [W/m^3]
  heat.mechanism<custom::VolumetricHeating>().power_density = power_density;

  tms::SimulationConfig config;
  config.density = 2500;    // [kg/m^3]
  config.mass_scale = 1e8;  // S_m: a quasi-static run (MODEL.md 1); the heat equation sees the real mass
  config.time_step = 2e-5;  // [s]: about 1/30 of the Hertz contact time at this S_m
  Simulation sim(tms::OpenMP{}, beads, law, heat, config);
  const double T0 = tms::temperature_sums(sim).mean;
  const double contacts0 = static_cast<double>(tms::contact_sums(sim).contacts);
  sim.run(2000);

  // The volume-weighted mean temperature rises at q / (rho c_p): conduction only moves heat about.
  const double rise = tms::temperature_sums(sim).mean - T0;
  const double expected = power_density / (config.density * heat.properties.heat_capacity) * sim.time();
  const double contacts = static_cast<double>(tms::contact_sums(sim).contacts);
  std::printf("tms %s custom model: %zu beads, t = %.3g s, bridges reach %.3g m: mean temperature +%.9g K "
              "(closed form +%.9g K), contacts %.0f -> %.0f\n",
              TMS_VERSION_STRING, sim.size(), sim.time(), sim.interaction_reach(), rise, expected, contacts0, contacts);
  const bool heat_ok = std::fabs(rise - expected) <= 1e-8 * expected;
  const bool pulled = contacts > contacts0;  // the bridges pull neighbours within their reach into contact
  return heat_ok && pulled ? 0 : 1;
}
