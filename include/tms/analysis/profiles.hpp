// tms/analysis/profiles.hpp: radial profiles in equal probe spheres along a diameter at mid-height
// (MODEL.md 8, paper Figs. 3-7): `count` spheres of radius D/(2 count) side by side along x through the
// axis, at normalised distance -1..1 (centre x / (D/2 - probe radius)). In each: the volume-weighted
// temperature (weight: the part of each particle inside the probe), the mean coordination and mean
// r_c/R of the particles whose centres lie inside, the local solid fraction (density.hpp). Host.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <vector>

#include "tms/analysis/density.hpp"
#include "tms/analysis/necks.hpp"
#include "tms/analysis/shrinkage.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// Volume-weighted mean of a per-particle field in the probe sphere (centre, radius); NaN if empty.
inline double probe_average(const ParticleSet& p, const std::vector<double>& field, const Vec3& centre, double radius) {
  if (field.size() != p.size()) throw std::invalid_argument("probe_average: one value per particle needed");
  double w = 0, s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v = sphere_intersection_volume(p.radius[i], radius, norm(p.position[i] - centre));
    w += v;
    s += v * field[i];
  }
  return w > 0 ? s / w : std::nan("");
}

struct ProfilePoint {
  double distance = 0;        // normalised -1..1 along the diameter
  Vec3 centre;                // probe centre [m]
  double radius = 0;          // probe radius [m]
  std::size_t particles = 0;  // centres inside
  double temperature = 0;     // volume-weighted [K]
  double coordination = 0;    // mean over particles inside
  double neck_ratio = 0;      // mean r_c/R over particles inside
  double solid_fraction = 0;  // local relative density
};

template <class Records>
std::vector<ProfilePoint> radial_profile(const ParticleSet& p, const Records& records, const SampleDimensions& dims,
                                         std::size_t count) {
  if (count == 0) throw std::invalid_argument("radial_profile: count must be >= 1");
  const std::vector<int> z = coordination_numbers(p.size(), records);
  const std::vector<double> neck = particle_neck_ratios(p, records);
  std::vector<double> temperature = p.temperature;
  temperature.resize(p.size(), 0.0);
  const double rp = dims.diameter / (2.0 * static_cast<double>(count));
  std::vector<ProfilePoint> out(count);
  for (std::size_t k = 0; k < count; ++k) {
    ProfilePoint& q = out[k];
    const double offset = -0.5 * dims.diameter + rp * (2.0 * static_cast<double>(k) + 1.0);
    q.centre = dims.centre + Vec3{offset, 0, 0};
    q.radius = rp;
    q.distance = count > 1 ? offset / (0.5 * dims.diameter - rp) : 0.0;
    q.temperature = probe_average(p, temperature, q.centre, rp);
    double zs = 0, ns = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (norm(p.position[i] - q.centre) <= rp) {
        ++q.particles;
        zs += z[i];
        ns += neck[i];
      }
    if (q.particles) {
      q.coordination = zs / static_cast<double>(q.particles);
      q.neck_ratio = ns / static_cast<double>(q.particles);
    }
    q.solid_fraction = local_solid_fraction(p, records, q.centre, rp);
  }
  return out;
}

}  // namespace tms
