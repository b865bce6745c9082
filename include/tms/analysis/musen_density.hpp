// tms/analysis/musen_density.hpp: relative density as the paper's framework (MUSEN) computes it, written
// here from its definition (docs/density.md names the MUSEN files read; no code of MUSEN is used).
//
// MUSEN's sample analysis measures the porosity of a sphere of analysis (centre, radius) as
//   porosity = 1 - sum_i V(particle_i inside the sphere) / V(sphere),
// each particle counted with the part of its sphere that lies inside (the sphere-sphere intersection),
// and overlapping particles each counted whole: the lens two particles share is counted twice, where
// tms's local_solid_fraction (density.hpp) counts it once. Its relative density is 1 - porosity, which
// can pass 1 in a sintered body. (MUSEN adds the volume of solid bonds lying wholly inside; the
// paper's sintering acts through contacts, not bonds, so there are none here.)
//
// MUSEN's package generator fills a volume to a target porosity with N = (1 - porosity) V / v_particle
// particles: its packing density is the sum of the particles' sphere volumes over the region's volume,
// lenses counted twice as well (musen_packing_density).
//
// Two forms of the sample density: a host function over a downloaded ParticleSet, and one reduced on
// the simulation's backend (particle_sums.hpp), equal up to the summation order.
#pragma once

#include <cstddef>
#include <stdexcept>

#include "tms/analysis/density.hpp"
#include "tms/analysis/particle_sums.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// MUSEN's relative density of the analysis sphere (centre, radius): every particle's part inside it
// over its volume, lenses counted in both particles. Host function.
inline double musen_solid_fraction(const ParticleSet& p, const Vec3& centre, double radius) {
  if (!(radius > 0)) throw std::invalid_argument("musen_solid_fraction: the analysis sphere's radius must be > 0");
  double v = 0;
  for (std::size_t i = 0; i < p.size(); ++i) v += sphere_intersection_volume(p.radius[i], radius, norm(p.position[i] - centre));
  return v / sphere_volume(radius);
}

// The same, reduced on the simulation's backend (nothing but the sum comes to the host).
template <ObservedSimulation Sim>
double musen_solid_fraction(const Sim& sim, const Vec3& centre, double radius) {
  if (!(radius > 0)) throw std::invalid_argument("musen_solid_fraction: the analysis sphere's radius must be > 0");
  return probe_sphere_volume(sim, centre, radius) / sphere_volume(radius);
}

// MUSEN's porosity of the analysis sphere: 1 - musen_solid_fraction.
inline double musen_porosity(double musen_solid_fraction_value) { return 1.0 - musen_solid_fraction_value; }

// MUSEN's packing density of a region of volume region_volume [m^3] holding the particles p: the sum of
// their sphere volumes over the region's (the package generator's target, 1 - porosity).
inline double musen_packing_density(const ParticleSet& p, double region_volume) {
  if (!(region_volume > 0)) throw std::invalid_argument("musen_packing_density: the region's volume must be > 0");
  double v = 0;
  for (double r : p.radius) v += sphere_volume(r);
  return v / region_volume;
}

}  // namespace tms
