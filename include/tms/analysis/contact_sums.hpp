// tms/analysis/contact_sums.hpp: the contact observables of a running Simulation, reduced on its own
// backend from the neighbour list, without downloading the contacts. The same quantities as the host
// functions over Simulation::contacts() (necks.hpp, density.hpp, regime.hpp), for observing a
// million-particle run every second of furnace time: a download of the contact list costs far more
// than the step (see benchmarks/RESULTS.md).
//
// Sums are deterministic (the backends' reduce_sum); they may differ from the host functions' sums in
// the last bits (another summation order). The sums over contacts are taken particle by particle, each
// over its row of the list (row_sum): a listed pair that does not touch adds +0.0, which changes no
// bit, so the sums depend only on the pairs that touch, not on which others the list holds (when it was
// last built): a system gathered from MPI ranks (tms/distributed/) gives the same bits.
#pragma once

#include <cstddef>
#include <stdexcept>

#include "tms/analysis/density.hpp"
#include "tms/analysis/necks.hpp"
#include "tms/contact/regime.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/core/vec3.hpp"
#include "tms/neighbor/verlet_list.hpp"

namespace tms {

namespace detail {
template <class View>
TMS_HD TMS_INLINE double listed_overlap(const View& q, int i, int j) {
  return q.radius[i] + q.radius[j] - norm(q.position[j] - q.position[i]);
}
}  // namespace detail

// sum_k f(k) over the pairs k of list l of n particles: each particle's row (its pairs with partners
// j > i, by j) summed in order, then the rows with the backend's reduce_sum.
template <class B, class F>
double row_sum(const B& backend, const PairListView& l, std::size_t n, F f) {
  return reduce_sum(backend, n, TMS_LAMBDA(std::size_t i) {
    double s = 0.0;
    for (int k = l.offsets[i]; k < l.offsets[i + 1]; ++k) s += f(static_cast<std::size_t>(k));
    return s;
  });
}

struct ContactSums {
  std::size_t particles = 0;
  std::size_t contacts = 0;            // listed pairs with delta > 0
  double neck_ratio_sum = 0;           // sum of r_c/R over contacts
  double neck_ratio_squared_sum = 0;   // sum of (r_c/R)^2 over contacts
  RegimeCounts regimes;                // active contacts by this step's regime (if the law records one)

  // The NeckStatistics that neck_statistics(particles, contacts) gives.
  NeckStatistics necks() const {
    NeckStatistics s;
    s.particles = particles;
    s.contacts = contacts;
    if (contacts) {
      s.mean_neck_ratio = neck_ratio_sum / static_cast<double>(contacts);
      s.mean_neck_ratio_squared = neck_ratio_squared_sum / static_cast<double>(contacts);
    }
    if (particles) s.mean_coordination = 2.0 * static_cast<double>(contacts) / static_cast<double>(particles);
    return s;
  }
};

// Contact sums of `sim` (any tms::Simulation).
template <class Sim>
ContactSums contact_sums(const Sim& sim) {
  using State = typename Sim::state_type;
  const auto& b = sim.backend();
  const auto p = sim.arrays().view();
  const PairListView l = sim.neighbor_list().view();
  const State* st = raw(sim.contact_states());
  const unsigned char* act = raw(sim.contact_active());
  const std::size_t np = l.pair_count;
  ContactSums s;
  s.particles = p.size;
  s.contacts = static_cast<std::size_t>(reduce_sum(b, np, TMS_LAMBDA(std::size_t k) {
    return detail::listed_overlap(p, l.first[k], l.second[k]) > 0 ? 1.0 : 0.0;
  }));
  s.neck_ratio_sum = row_sum(b, l, p.size, TMS_LAMBDA(std::size_t k) {
    const int i = l.first[k], j = l.second[k];
    const double d = detail::listed_overlap(p, i, j);
    return d > 0 ? neck_ratio(p.radius[i], p.radius[j], d) : 0.0;
  });
  s.neck_ratio_squared_sum = row_sum(b, l, p.size, TMS_LAMBDA(std::size_t k) {
    const int i = l.first[k], j = l.second[k];
    const double d = detail::listed_overlap(p, i, j);
    const double x = d > 0 ? neck_ratio(p.radius[i], p.radius[j], d) : 0.0;
    return x * x;
  });
  if constexpr (requires(const State& x) { x.regime; }) {
    std::size_t* counts[3] = {&s.regimes.elastic, &s.regimes.sintering, &s.regimes.sintering_repulsion};
    const Regime regimes[3] = {Regime::elastic, Regime::sintering, Regime::sintering_repulsion};
    for (int r = 0; r < 3; ++r) {
      const Regime which = regimes[r];
      *counts[r] = static_cast<std::size_t>(reduce_sum(b, np, TMS_LAMBDA(std::size_t k) {
        return Sim::contact_live(act[k]) && st[k].regime == which ? 1.0 : 0.0;
      }));
    }
  }
  (void)st;
  (void)act;
  return s;
}

// Volume of the lens caps whose centre lies in the probe sphere (centre, radius) [m^3], as
// local_solid_fraction counts them.
template <class Sim>
double probe_lens_volume(const Sim& sim, const Vec3& centre, double radius) {
  const auto p = sim.arrays().view();
  const PairListView l = sim.neighbor_list().view();
  const Vec3 c = centre;
  const double rp = radius;
  return row_sum(sim.backend(), l, p.size, TMS_LAMBDA(std::size_t k) {
    const int i = l.first[k], j = l.second[k];
    const double d = detail::listed_overlap(p, i, j);
    if (!(d > 0)) return 0.0;
    const double ri = p.radius[i], rj = p.radius[j];
    const Vec3 dx = p.position[j] - p.position[i];
    const double dist = norm(dx);
    if (!(dist > 0)) return 0.0;
    const double a = (dist * dist + ri * ri - rj * rj) / (2.0 * dist);  // as local_solid_fraction
    const Vec3 lens_centre = p.position[i] + (a / dist) * dx;
    return norm(lens_centre - c) <= rp ? lens_volume(ri, rj, d) : 0.0;
  });
}

// Solid fraction in the probe sphere (centre, radius) from the particles (host) and the lens volume
// from probe_lens_volume: what local_solid_fraction(particles, sim.contacts(), centre, radius) gives.
inline double local_solid_fraction(const ParticleSet& p, double lens_volume_in_probe, const Vec3& centre, double radius) {
  if (!(radius > 0)) throw std::invalid_argument("local_solid_fraction: probe radius must be > 0");
  double v = 0;
  for (std::size_t i = 0; i < p.size(); ++i) v += sphere_intersection_volume(p.radius[i], radius, norm(p.position[i] - centre));
  return (v - lens_volume_in_probe) / sphere_volume(radius);
}

}  // namespace tms
