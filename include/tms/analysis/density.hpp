// tms/analysis/density.hpp: relative density three ways (MODEL.md 8), host functions:
//   bulk         rho_0 V_0 / V(t), V from the sample's height and mid-height diameter (shrinkage.hpp);
//   neck-based   rho_0 / (1 - <r_c^2>/(4 R^2))^3 (Coble-type: each neck shortens the centre distance
//                by delta = r_c^2/(2R), a linear strain r_c^2/(4R^2));
//   local        the solid fraction inside a probe sphere: the volume of every particle inside it minus
//                the lens caps where particles overlap (a lens counts when its centre, on the line of
//                centres, lies inside the probe: exact for lenses far from the probe's surface).
// Records: any range with members i, j, overlap (e.g. Simulation::contacts()).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>

#include "tms/analysis/necks.hpp"
#include "tms/config.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// (These three are host and device functions: tms/analysis/contact_sums.hpp calls them in kernels.)
TMS_HD TMS_INLINE double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// Volume of the intersection of two spheres of radii a, b whose centres are d apart [m^3].
TMS_HD TMS_INLINE double sphere_intersection_volume(double a, double b, double d) {
  if (d >= a + b) return 0.0;
  const double small = a < b ? a : b;
  if (d <= (a > b ? a - b : b - a)) return sphere_volume(small);  // one inside the other
  const double s = a + b - d;
  return std::numbers::pi * s * s * (d * d + 2.0 * d * (a + b) - 3.0 * (a - b) * (a - b)) / (12.0 * d);
}

// The lens where two particles overlap (the "lens caps" of MODEL.md 8) [m^3].
TMS_HD TMS_INLINE double lens_volume(double ri, double rj, double overlap) {
  if (!(overlap > 0)) return 0.0;
  return sphere_intersection_volume(ri, rj, ri + rj - overlap);
}

// Solid volume of the whole packing: sum of sphere volumes minus the lenses [m^3].
template <class Records>
double solid_volume(const ParticleSet& p, const Records& records) {
  double v = 0;
  for (double r : p.radius) v += sphere_volume(r);
  for (const auto& c : records)
    if (c.overlap > 0) v -= lens_volume(p.radius[c.i], p.radius[c.j], c.overlap);
  return v;
}

// Solid fraction inside the probe sphere (centre, radius).
template <class Records>
double local_solid_fraction(const ParticleSet& p, const Records& records, const Vec3& centre, double radius) {
  if (!(radius > 0)) throw std::invalid_argument("local_solid_fraction: probe radius must be > 0");
  double v = 0;
  for (std::size_t i = 0; i < p.size(); ++i) v += sphere_intersection_volume(p.radius[i], radius, norm(p.position[i] - centre));
  for (const auto& c : records) {
    if (!(c.overlap > 0)) continue;
    const double ri = p.radius[c.i], rj = p.radius[c.j];
    const Vec3 d = p.position[c.j] - p.position[c.i];
    const double dist = norm(d);
    if (!(dist > 0)) continue;
    // the lens centre: where the two spheres' surfaces' intersection plane meets the line of centres
    const double a = (dist * dist + ri * ri - rj * rj) / (2.0 * dist);
    const Vec3 lens_centre = p.position[c.i] + (a / dist) * d;
    if (norm(lens_centre - centre) <= radius) v -= lens_volume(ri, rj, c.overlap);
  }
  return v / sphere_volume(radius);
}

// Bulk relative density rho_0 V_0 / V.
inline double bulk_relative_density(double initial_density, double initial_volume, double volume) {
  if (!(volume > 0)) throw std::invalid_argument("bulk_relative_density: volume must be > 0");
  return initial_density * initial_volume / volume;
}

// Neck-based (Coble-type) relative density rho_0 / (1 - <r_c^2>/(4 R^2))^3; mean_neck_ratio_squared is
// <r_c^2/R^2> (NeckStatistics::mean_neck_ratio_squared).
inline double neck_relative_density(double initial_density, double mean_neck_ratio_squared) {
  const double strain = 0.25 * mean_neck_ratio_squared;
  if (!(strain < 1)) throw std::invalid_argument("neck_relative_density: <r_c^2>/(4R^2) must be < 1");
  const double s = 1.0 - strain;
  return initial_density / (s * s * s);
}

}  // namespace tms
