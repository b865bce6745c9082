// tms/analysis/necks.hpp: contact statistics of a packing (MODEL.md 8): coordination numbers
// (contacts with delta > 0), neck sizes r_c/R with r_c = sqrt(4 R* delta) and R = 2 R* (MODEL.md 2),
// their means and histogram. Host functions over a ParticleSet and any range of contact records with
// members i, j (particle indices) and overlap (delta [m]), e.g. Simulation::contacts(). Overlaps are
// taken from the records; a record with overlap <= 0 is a listed neighbour, not a contact.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "tms/config.hpp"
#include "tms/core/particles.hpp"

namespace tms {

// r_c / R of a contact between spheres of radii ri, rj at overlap delta: sqrt(4 R* delta) / (2 R*).
TMS_HD TMS_INLINE double neck_ratio(double ri, double rj, double overlap) {
  if (!(overlap > 0)) return 0.0;
  const double rs = ri * rj / (ri + rj);
  return std::sqrt(4.0 * rs * overlap) / (2.0 * rs);
}

namespace detail {
template <class Rec>
void check_record(const Rec& c, std::size_t n) {
  if (c.i < 0 || c.j < 0 || static_cast<std::size_t>(c.i) >= n || static_cast<std::size_t>(c.j) >= n)
    throw std::invalid_argument("contact record (" + std::to_string(c.i) + ", " + std::to_string(c.j) +
                                ") names a particle outside 0.." + std::to_string(n - 1));
}
}  // namespace detail

// Contacts (delta > 0) per particle.
template <class Records>
std::vector<int> coordination_numbers(std::size_t n, const Records& records) {
  std::vector<int> z(n, 0);
  for (const auto& c : records) {
    if (!(c.overlap > 0)) continue;
    detail::check_record(c, n);
    ++z[c.i];
    ++z[c.j];
  }
  return z;
}

// Mean r_c/R of each particle's contacts (0 for a particle without contacts).
template <class Records>
std::vector<double> particle_neck_ratios(const ParticleSet& p, const Records& records) {
  const std::size_t n = p.size();
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (const auto& c : records) {
    if (!(c.overlap > 0)) continue;
    detail::check_record(c, n);
    const double x = neck_ratio(p.radius[c.i], p.radius[c.j], c.overlap);
    sum[c.i] += x, sum[c.j] += x;
    ++count[c.i], ++count[c.j];
  }
  for (std::size_t i = 0; i < n; ++i) sum[i] = count[i] ? sum[i] / count[i] : 0.0;
  return sum;
}

struct NeckStatistics {
  std::size_t particles = 0;
  std::size_t contacts = 0;            // pairs with delta > 0
  double mean_coordination = 0;        // 2 contacts / particles
  double mean_neck_ratio = 0;          // <r_c/R> over contacts
  double mean_neck_ratio_squared = 0;  // <r_c^2/R^2> over contacts (Coble-type density, density.hpp)
};

template <class Records>
NeckStatistics neck_statistics(const ParticleSet& p, const Records& records) {
  NeckStatistics s;
  s.particles = p.size();
  for (const auto& c : records) {
    if (!(c.overlap > 0)) continue;
    detail::check_record(c, p.size());
    const double x = neck_ratio(p.radius[c.i], p.radius[c.j], c.overlap);
    ++s.contacts;
    s.mean_neck_ratio += x;
    s.mean_neck_ratio_squared += x * x;
  }
  if (s.contacts) {
    s.mean_neck_ratio /= static_cast<double>(s.contacts);
    s.mean_neck_ratio_squared /= static_cast<double>(s.contacts);
  }
  if (s.particles) s.mean_coordination = 2.0 * static_cast<double>(s.contacts) / static_cast<double>(s.particles);
  return s;
}

// Histogram of r_c/R over [0, max_ratio) in `bins` equal bins (values >= max_ratio go to the last bin).
template <class Records>
std::vector<std::size_t> neck_histogram(const ParticleSet& p, const Records& records, std::size_t bins,
                                        double max_ratio = 1.0) {
  if (bins == 0 || !(max_ratio > 0)) throw std::invalid_argument("neck_histogram: bins must be >= 1 and max_ratio > 0");
  std::vector<std::size_t> h(bins, 0);
  for (const auto& c : records) {
    if (!(c.overlap > 0)) continue;
    detail::check_record(c, p.size());
    const double x = neck_ratio(p.radius[c.i], p.radius[c.j], c.overlap);
    std::size_t b = static_cast<std::size_t>(x / max_ratio * static_cast<double>(bins));
    h[b < bins ? b : bins - 1]++;
  }
  return h;
}

}  // namespace tms
