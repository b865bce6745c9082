// tests/support/green_body.hpp: a small green body held across the sintering switch, shared by the
// backend suites and the MPI suite.
#pragma once

#include <cstddef>
#include <cstdint>

#include <tms/core/particles.hpp>
#include <tms/sample/container.hpp>
#include <tms/sample/outer_layer.hpp>
#include <tms/sample/packing.hpp>
#include <tms/thermal/conduction.hpp>
#include <tms/thermal/convection.hpp>
#include <tms/thermal/radiation.hpp>

namespace tms_test {

// A small green body (about `count` particles) held across the regime switch: the lower half is below
// T_min (elastic contacts), the upper half above (sintering, implicit viscosity), the outer layer
// flagged for radiation and convection.
template <class B>
tms::ParticleSet green_body_across_t_min(double T_min, std::size_t count = 700, std::uint64_t seed = 5) {
  tms::PackingSpec spec;
  spec.packing_fraction = 0.58;  // loose enough to relax quickly in so small a container
  spec.container = tms::cylinder_for(count, spec.radius, spec.packing_fraction);
  spec.seed = seed;
  tms::ParticleSet ps = tms::generate_packing(B{}, spec);
  const tms::Cylinder c = tms::bounding_cylinder(ps);
  tms::mark_outer_layer(ps, c, spec.radius);
  ps.complete();
  const double z_lo = c.centre.z - 0.5 * c.height;
  for (std::size_t i = 0; i < ps.size(); ++i)
    ps.temperature[i] = T_min - 40.0 + 80.0 * (ps.position[i].z - z_lo) / c.height;
  return ps;
}

// The heat parameters of the paper's 22 um sample (MODEL.md 5) for a Heat model with conduction,
// radiation and convection: S_l for conduction, S_a for the surface mechanisms.
template <class Heat>
typename Heat::Params paper_sample_heat() {
  typename Heat::Params heat;
  heat.template mechanism<tms::Conduction>().length_scaling = 1.21e-6;
  heat.template mechanism<tms::Radiation>().area_scaling = 1.1e-3;
  heat.template mechanism<tms::Convection>().area_scaling = 1.1e-3;
  return heat;
}

}  // namespace tms_test
