// tms/sample/defects.hpp: artificial pores (mesopores) in a green body (MODEL.md 6): every particle
// whose centre lies inside one of `count` randomly placed spheres is removed. Host function, run once
// on the generated or loaded sample.
//
// Pores lie wholly inside the container, radii uniform in [min_radius, max_radius], centres uniform
// where the pore fits; with allow_overlap = false a pore that would intersect an earlier one is drawn
// again. The numbers come from the same counter-based generator as the packing (seed, pore stream).
// The removed solid volume is about packing fraction x pore volume: the pores' boundaries cut
// through particles, which stay or go by their centres.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"
#include "tms/sample/packing.hpp"

namespace tms {

struct DefectSpec {
  Container container;             // the pores lie wholly inside it
  std::size_t count = 0;           // number of pores
  double min_radius = 0;           // pore radii uniform in [min_radius, max_radius] [m]
  double max_radius = 0;
  bool allow_overlap = false;      // may pores intersect each other?
  std::uint64_t seed = 1;
  std::size_t max_attempts = 100000;  // draws per pore before giving up (allow_overlap = false)
};

struct Pore {
  Vec3 centre;  // [m]
  double radius = 0;  // [m]
};

struct DefectReport {
  std::vector<Pore> pores;
  std::size_t removed = 0;       // particles removed
  std::size_t flagged = 0;       // remaining particles flagged tms::flag::defect (centre within r_p + 2 R_i)
  double removed_volume = 0;     // sum of the removed spheres' volumes [m^3]
  double pore_volume = 0;        // sum of the pores' volumes [m^3] (their union's if they do not overlap)
  double porosity_added = 0;     // removed_volume / container volume
};

// Places the pores (without touching any particle).
inline std::vector<Pore> place_pores(const DefectSpec& spec) {
  const char* who = "tms::place_pores";
  spec.container.validate(who);
  if (!(spec.min_radius > 0) || !(spec.max_radius >= spec.min_radius) || !std::isfinite(spec.max_radius))
    throw std::invalid_argument(std::string(who) + ": pore radii must satisfy 0 < min_radius <= max_radius, got [" +
                                std::to_string(spec.min_radius) + ", " + std::to_string(spec.max_radius) + "] m");
  if (spec.max_radius >= spec.container.inner_size())
    throw std::invalid_argument(std::string(who) + ": max_radius = " + std::to_string(spec.max_radius) +
                                " m does not fit in the container (largest sphere radius " +
                                std::to_string(spec.container.inner_size()) + " m)");
  std::vector<Pore> pores;
  std::uint64_t counter = 0;
  const auto u = [&]() { return detail::uniform01(spec.seed, detail::stream_pore, counter++); };
  for (std::size_t k = 0; k < spec.count; ++k) {
    bool placed = false;
    for (std::size_t attempt = 0; attempt < spec.max_attempts && !placed; ++attempt) {
      Pore p;
      p.radius = spec.min_radius + (spec.max_radius - spec.min_radius) * u();
      const double u1 = u(), u2 = u(), u3 = u();
      p.centre = spec.container.point(u1, u2, u3, p.radius);
      placed = true;
      if (!spec.allow_overlap)
        for (const Pore& q : pores)
          if (norm(p.centre - q.centre) < p.radius + q.radius) {
            placed = false;
            break;
          }
      if (placed) pores.push_back(p);
    }
    if (!placed)
      throw std::runtime_error(std::string(who) + ": could not place pore " + std::to_string(k + 1) + " of " +
                               std::to_string(spec.count) + " without overlap in " +
                               std::to_string(spec.max_attempts) +
                               " draws; use fewer or smaller pores, or allow_overlap = true");
  }
  return pores;
}

// Removes the particles inside the given pores (centre closer than the pore radius), flags the
// remaining particles around them (tms::flag::defect, centre within r_p + 2 R_i) and reports the
// porosity added relative to `container_volume`. Completes the set first (ParticleSet::complete()).
inline DefectReport remove_inside(ParticleSet& particles, const std::vector<Pore>& pores, double container_volume) {
  if (particles.radius.size() != particles.size())
    throw std::invalid_argument("tms::remove_inside: " + std::to_string(particles.size()) + " positions but " +
                                std::to_string(particles.radius.size()) + " radii");
  particles.complete();
  DefectReport rep;
  rep.pores = pores;
  for (const Pore& p : pores) rep.pore_volume += 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
  const std::size_t n = particles.size();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = particles.position[i];
    const double r = particles.radius[i];
    bool inside = false, near = false;
    for (const Pore& p : pores) {
      const double d = norm(x - p.centre);
      if (d < p.radius) {
        inside = true;
        break;
      }
      if (d < p.radius + 2.0 * r) near = true;
    }
    if (inside) {
      ++rep.removed;
      rep.removed_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
      continue;
    }
    if (near) {
      particles.flags[i] |= flag::defect;
      ++rep.flagged;
    }
    if (kept != i) {
      particles.position[kept] = particles.position[i];
      particles.radius[kept] = particles.radius[i];
      particles.velocity[kept] = particles.velocity[i];
      particles.angular_velocity[kept] = particles.angular_velocity[i];
      particles.temperature[kept] = particles.temperature[i];
      particles.material[kept] = particles.material[i];
      particles.flags[kept] = particles.flags[i];
    }
    ++kept;
  }
  particles.position.resize(kept);
  particles.radius.resize(kept);
  particles.velocity.resize(kept);
  particles.angular_velocity.resize(kept);
  particles.temperature.resize(kept);
  particles.material.resize(kept);
  particles.flags.resize(kept);
  rep.porosity_added = container_volume > 0 ? rep.removed_volume / container_volume : 0.0;
  return rep;
}

// Places spec.count pores in spec.container and removes the particles inside them.
inline DefectReport add_defects(ParticleSet& particles, const DefectSpec& spec) {
  return remove_inside(particles, place_pores(spec), spec.container.volume());
}

}  // namespace tms
