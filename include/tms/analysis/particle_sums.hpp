// tms/analysis/particle_sums.hpp: the particle observables of a running Simulation (the sample's size,
// probe averages, the local solid fraction, mean temperatures, nearest particles), reduced on its own
// backend: only scalars, and a few thousand candidate values for the sample's size, come to the host.
// The same quantities as the host functions over Simulation::particles() (shrinkage.hpp, profiles.hpp,
// density.hpp), for observing a million-particle GPU run every second of furnace time without
// downloading it (contact_sums.hpp does the same for the contact observables).
//
// Sums are deterministic (the backends' reduce_sum) and may differ from the host functions' sums in
// the last bits (another summation order). Extremes (reduce_min/reduce_max) are exact. The sample's
// height equals sample_dimensions(particles) bit for bit; its diameter differs only through the
// centroid's summation order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "tms/analysis/contact_sums.hpp"
#include "tms/analysis/density.hpp"
#include "tms/analysis/shrinkage.hpp"
#include "tms/concepts.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

// What these observers need of a simulation: its backend and its backend-resident particle arrays.
template <class S>
concept ObservedSimulation = requires(const S& s) {
  typename S::backend_type;
  s.backend();
  s.arrays();
  s.size();
};

namespace detail {

// The mean of the k largest entries of v (a backend vector; entries of -HUGE_VAL, i.e. -inf, do not
// count, and at least k entries must be finite), summed as the host's mean_of_largest sums them. A
// bisection on the value with counting reductions finds a threshold that at least k and at most
// max(4k, 4096) entries reach (unless ties stop it); those come to the host, which selects, sorts and
// sums the k largest. The result is the host function's over the same values, bit for bit, because the
// k largest of the candidates are the k largest of all.
template <class B>
double mean_of_largest(const B& b, const typename B::template vector<double>& v, std::size_t k) {
  const std::size_t n = v.size();
  const double* x = raw(v);
  double lo = reduce_min(b, n, TMS_LAMBDA(std::size_t i) { return x[i] == -HUGE_VAL ? HUGE_VAL : x[i]; });
  double hi = reduce_max(b, n, TMS_LAMBDA(std::size_t i) { return x[i]; });
  if (!(std::isfinite(lo) && std::isfinite(hi)))
    throw std::runtime_error("sample_dimensions: non-finite particle positions or radii (the run went unstable?)");
  // invariant: at least k entries are >= lo
  std::size_t reach = static_cast<std::size_t>(reduce_sum(b, n, TMS_LAMBDA(std::size_t i) { return x[i] >= lo ? 1.0 : 0.0; }));
  const std::size_t few = std::max<std::size_t>(4 * k, 4096);
  for (int it = 0; it < 128 && reach > few; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;  // lo and hi adjacent: the rest are ties
    const std::size_t c = static_cast<std::size_t>(reduce_sum(b, n, TMS_LAMBDA(std::size_t i) { return x[i] >= mid ? 1.0 : 0.0; }));
    if (c >= k) lo = mid, reach = c;
    else hi = mid;
  }
  // the candidates (entries >= lo), compacted in index order
  typename B::template vector<unsigned> flag(n), slot(n);
  unsigned* f = raw(flag);
  const double t = lo;
  parallel_for(b, n, TMS_LAMBDA(std::size_t i) { f[i] = x[i] >= t ? 1u : 0u; });
  const unsigned count = exclusive_scan(b, flag, slot);
  typename B::template vector<double> picked(count);
  double* out = raw(picked);
  const unsigned* s = raw(slot);
  parallel_for(b, n, TMS_LAMBDA(std::size_t i) {
    if (x[i] >= t) out[s[i]] = x[i];
  });
  std::vector<double> host = to_host(b, picked);
  if (host.size() < k) throw std::runtime_error("sample_dimensions: fewer finite values than the extremes averaged");
  return tms::detail::mean_of_largest(std::move(host), k);
}

// The sample's axis and extent: the mean x and y of the centres, the lowest and highest centre z.
struct AxialFrame {
  double cx, cy, zlo, zhi;
};
template <ObservedSimulation Sim>
AxialFrame axial_frame(const Sim& sim) {
  const auto& b = sim.backend();
  const auto p = sim.arrays().view();
  const std::size_t n = p.size;
  return {reduce_sum(b, n, TMS_LAMBDA(std::size_t i) { return p.position[i].x; }) / static_cast<double>(n),
          reduce_sum(b, n, TMS_LAMBDA(std::size_t i) { return p.position[i].y; }) / static_cast<double>(n),
          reduce_min(b, n, TMS_LAMBDA(std::size_t i) { return p.position[i].z; }),
          reduce_max(b, n, TMS_LAMBDA(std::size_t i) { return p.position[i].z; })};
}

}  // namespace detail

// The sample's size (the definition of sample_dimensions(const ParticleSet&) in shrinkage.hpp), on the
// simulation's backend.
template <ObservedSimulation Sim>
SampleDimensions sample_dimensions(const Sim& sim, double slab_fraction = 0.1) {
  using B = typename Sim::backend_type;
  const B& b = sim.backend();
  const auto p = sim.arrays().view();
  const std::size_t n = p.size;
  if (n == 0) throw std::invalid_argument("sample_dimensions: no particles");
  const detail::AxialFrame frame = detail::axial_frame(sim);
  const double cx = frame.cx, cy = frame.cy, zlo = frame.zlo, zhi = frame.zhi;
  const std::size_t k = extreme_count(n);
  typename B::template vector<double> v(n);
  double* w = raw(v);
  SampleDimensions d;
  parallel_for(b, n, TMS_LAMBDA(std::size_t i) { w[i] = p.position[i].z + p.radius[i]; });
  const double top = detail::mean_of_largest(b, v, k);
  parallel_for(b, n, TMS_LAMBDA(std::size_t i) { w[i] = -(p.position[i].z - p.radius[i]); });
  d.height = top + detail::mean_of_largest(b, v, k);
  const double zmid = 0.5 * (zlo + zhi), half = slab_fraction * (zhi - zlo);
  const std::size_t ring = static_cast<std::size_t>(
      reduce_sum(b, n, TMS_LAMBDA(std::size_t i) { return std::abs(p.position[i].z - zmid) <= half ? 1.0 : 0.0; }));
  const bool all = ring == 0;  // as the host function: the whole sample when the slab is empty
  parallel_for(b, n, TMS_LAMBDA(std::size_t i) {
    w[i] = all || std::abs(p.position[i].z - zmid) <= half ? std::hypot(p.position[i].x - cx, p.position[i].y - cy) + p.radius[i]
                                                           : -HUGE_VAL;
  });
  d.diameter = 2.0 * detail::mean_of_largest(b, v, extreme_count(all ? n : ring));
  d.centre = {cx, cy, zmid};
  d.volume = 0.25 * std::numbers::pi * d.diameter * d.diameter * d.height;
  return d;
}

// The diameters of the sample's bottom and top layers (a part sintering on a substrate: the base
// shrinks less): the mid-height diameter's definition above, 2 <rho_i + R_i> over the k farthest from
// the axis (k = extreme_count of the layer's particles), over the particles whose centres lie within
// `thickness` of the lowest and of the highest centre.
struct LayerDiameters {
  double bottom = 0, top = 0;  // [m]
};
// One layer's (centres with lo <= z <= hi), about the axis through (cx, cy).
template <ObservedSimulation Sim>
double layer_diameter(const Sim& sim, double cx, double cy, double lo, double hi) {
  using B = typename Sim::backend_type;
  const B& b = sim.backend();
  const auto p = sim.arrays().view();
  const std::size_t n = p.size;
  const std::size_t count = static_cast<std::size_t>(
      reduce_sum(b, n, TMS_LAMBDA(std::size_t i) { return p.position[i].z >= lo && p.position[i].z <= hi ? 1.0 : 0.0; }));
  typename B::template vector<double> v(n);
  double* w = raw(v);
  parallel_for(b, n, TMS_LAMBDA(std::size_t i) {
    w[i] = p.position[i].z >= lo && p.position[i].z <= hi ? std::hypot(p.position[i].x - cx, p.position[i].y - cy) + p.radius[i]
                                                           : -HUGE_VAL;
  });
  return 2.0 * detail::mean_of_largest(b, v, extreme_count(count));
}
template <ObservedSimulation Sim>
LayerDiameters end_layer_diameters(const Sim& sim, double thickness) {
  if (sim.size() == 0) throw std::invalid_argument("end_layer_diameters: no particles");
  const detail::AxialFrame f = detail::axial_frame(sim);
  return {layer_diameter(sim, f.cx, f.cy, f.zlo, f.zlo + thickness), layer_diameter(sim, f.cx, f.cy, f.zhi - thickness, f.zhi)};
}

// The volume of the particles' parts inside the probe sphere (centre, radius), lenses counted twice [m^3].
template <ObservedSimulation Sim>
double probe_sphere_volume(const Sim& sim, const Vec3& centre, double radius) {
  const auto p = sim.arrays().view();
  const Vec3 c = centre;
  const double rp = radius;
  return reduce_sum(sim.backend(), p.size, TMS_LAMBDA(std::size_t i) {
    return sphere_intersection_volume(p.radius[i], rp, norm(p.position[i] - c));
  });
}

// The volume-weighted temperature in the probe sphere (centre, radius): what probe_average(particles,
// particles.temperature, centre, radius) gives (profiles.hpp); NaN when no particle reaches into it.
template <ObservedSimulation Sim>
double probe_average_temperature(const Sim& sim, const Vec3& centre, double radius) {
  const auto& b = sim.backend();
  const auto p = sim.arrays().view();
  const Vec3 c = centre;
  const double rp = radius;
  const double w = probe_sphere_volume(sim, centre, radius);
  const double s = reduce_sum(b, p.size, TMS_LAMBDA(std::size_t i) {
    return sphere_intersection_volume(p.radius[i], rp, norm(p.position[i] - c)) * p.temperature[i];
  });
  return w > 0 ? s / w : std::nan("");
}

// The solid fraction in the probe sphere (centre, radius): what local_solid_fraction(particles,
// contacts, centre, radius) gives (density.hpp), from the particles and the listed pairs.
template <ObservedSimulation Sim>
double local_solid_fraction(const Sim& sim, const Vec3& centre, double radius) {
  if (!(radius > 0)) throw std::invalid_argument("local_solid_fraction: probe radius must be > 0");
  return (probe_sphere_volume(sim, centre, radius) - probe_lens_volume(sim, centre, radius)) / sphere_volume(radius);
}

struct TemperatureSums {
  double mean = 0;          // volume-weighted mean over all particles, sum R^3 T / sum R^3 [K]
  double outer_mean = 0;    // plain mean over the particles flagged outer [K] (mean when there are none)
  std::size_t outer = 0;    // how many are flagged outer
};

template <ObservedSimulation Sim>
TemperatureSums temperature_sums(const Sim& sim) {
  const auto& b = sim.backend();
  const auto p = sim.arrays().view();
  const std::size_t n = p.size;
  if (n == 0) throw std::invalid_argument("temperature_sums: no particles");
  const double ws = reduce_sum(b, n, TMS_LAMBDA(std::size_t i) { return p.radius[i] * p.radius[i] * p.radius[i]; });
  const double ts = reduce_sum(b, n, TMS_LAMBDA(std::size_t i) {
    return p.radius[i] * p.radius[i] * p.radius[i] * p.temperature[i];
  });
  const unsigned outer_bit = flag::outer;
  const double no = reduce_sum(b, n, TMS_LAMBDA(std::size_t i) { return (p.flags[i] & outer_bit) ? 1.0 : 0.0; });
  const double so = reduce_sum(b, n, TMS_LAMBDA(std::size_t i) { return (p.flags[i] & outer_bit) ? p.temperature[i] : 0.0; });
  TemperatureSums t;
  t.mean = ts / ws;
  t.outer = static_cast<std::size_t>(no);
  t.outer_mean = t.outer ? so / no : t.mean;
  return t;
}

// The smallest distance from a point to a particle's surface, min_i |x_i - c| - R_i [m] (negative when
// the point is inside a particle); exact.
template <ObservedSimulation Sim>
double nearest_surface_distance(const Sim& sim, const Vec3& point) {
  const auto p = sim.arrays().view();
  const Vec3 c = point;
  return reduce_min(sim.backend(), p.size, TMS_LAMBDA(std::size_t i) { return norm(p.position[i] - c) - p.radius[i]; });
}

// The temperature of the particle whose centre is nearest to a point (of equally near ones, within a
// few rounding errors, the hottest) [K]. The distances are computed in two kernels, which a GPU compiler
// may contract differently, hence the few ulps of slack in the second.
template <ObservedSimulation Sim>
double nearest_particle_temperature(const Sim& sim, const Vec3& point) {
  const auto& b = sim.backend();
  const auto p = sim.arrays().view();
  const Vec3 c = point;
  const double dmin = reduce_min(b, p.size, TMS_LAMBDA(std::size_t i) { return norm(p.position[i] - c); });
  const double near = dmin + 8.0 * std::numeric_limits<double>::epsilon() * dmin;
  return reduce_max(b, p.size, TMS_LAMBDA(std::size_t i) { return norm(p.position[i] - c) <= near ? p.temperature[i] : -HUGE_VAL; });
}

}  // namespace tms
