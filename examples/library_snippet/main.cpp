// A green body of 400 alumina particles put into a furnace at 1350 °C: 300 steps of 10 ms of the TMS
// contact law with conduction, radiation and convection. Prints how far the sample has warmed.
#include <cstdio>

#include <tms/backend/openmp.hpp>  // or <tms/backend/cuda.hpp> and tms::Cuda under nvcc
#include <tms/tms.hpp>             // every header of the physics and the core

int main() {
  // 400 spheres of R0 = 0.1 um packed in a cylinder, radii then scaled by 1.015 (MODEL.md 6); 25 °C.
  tms::PackingSpec packing;
  packing.packing_fraction = 0.55;  // below the 0.62 of large bodies: the walls of a small one loosen it
  packing.container = tms::cylinder_for(400, packing.radius, packing.packing_fraction);
  tms::ParticleSet particles = tms::generate_packing(tms::OpenMP{}, packing);
  const tms::Cylinder sample = tms::bounding_cylinder(particles);
  tms::mark_outer_layer(particles, sample, packing.radius);  // radiation and convection heat these

  // The numerical sample stands for a 10 mm one (thermal similarity, MODEL.md 5).
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction, tms::Radiation, tms::Convection>;
  const auto scaling = tms::ThermalSimilarity::from_diameters(2 * sample.radius, 10e-3);
  Heat::Params heat;
  heat.mechanism<tms::Conduction>().length_scaling = scaling.length_scaling;
  heat.mechanism<tms::Radiation>().area_scaling = scaling.area_scaling;
  heat.mechanism<tms::Convection>().area_scaling = scaling.area_scaling;

  tms::SimulationConfig config;
  config.time_step = 0.01;     // [s]
  config.mass_scale = 1.8e19;  // S_m, the paper's mass scaling (MODEL.md 1)
  using Simulation = tms::Simulation<tms::OpenMP, tms::TmsContact<>, Heat>;
  Simulation sim(tms::OpenMP{}, particles, tms::TmsContact<>::make(), heat, config);
  sim.set_environment([](double /*time*/) { return 1623.15; });  // furnace temperature [K]
  sim.run(300);

  const tms::TemperatureSums T = tms::temperature_sums(sim);
  std::printf("%zu particles after %.1f s in the furnace at 1350 °C: mean %.0f °C, outer layer %.0f °C\n", sim.size(),
              sim.time(), T.mean - 273.15, T.outer_mean - 273.15);
}
