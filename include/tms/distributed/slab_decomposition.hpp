// tms/distributed/slab_decomposition.hpp: the sample cut into one slab per rank along one axis, the
// cuts placed so that each slab holds about the same number of particles, or the same measured cost
// (found by bisection on the cut positions with a global count per round, so no rank ever sees all the
// coordinates).
//
// Rank r owns the particles whose coordinate a along the axis lies in [cut[r-1], cut[r]) (the first
// slab reaches -infinity, the last +infinity) and holds as ghosts the others' particles within the
// ghost width of its slab: a in [cut[r-1] - w, cut[r] + w). With w at least the largest pair distance
// the neighbour list looks at (2 R_max + reach + skin), every partner of an owned particle is held by
// its rank until some particle has moved half the skin (the list's own rebuild rule).
//
// Where the cuts lie changes no result: every rank sums each particle's pairs in the global order
// (tms/distributed/distributed_simulation.hpp), so any decomposition gives the same bits.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"
#include "tms/distributed/communicator.hpp"

namespace tms::distributed {

class SlabDecomposition {
 public:
  SlabDecomposition() = default;
  SlabDecomposition(int axis, std::vector<double> cuts, double ghost_width)
      : axis_(axis), cuts_(std::move(cuts)), width_(ghost_width) {}

  // Cuts that balance the particle count: coordinates are each rank's owned particles' positions along
  // `axis`. With weight w (this rank's particles each count w >= 1, an integer so that every rank sums
  // the same totals exactly and finds the same cuts): cuts that balance the summed weight instead.
  // Collective. Throws (on every rank) if a coordinate is NaN or infinite.
  static SlabDecomposition balanced(const Communicator& comm, int axis, std::vector<double> coordinates,
                                    double ghost_width, long long weight = 1) {
    if (weight < 1)
      throw std::invalid_argument("tms::distributed::SlabDecomposition: weight " + std::to_string(weight) + " < 1");
    int bad = 0;
    for (double a : coordinates) bad |= !std::isfinite(a);
    if (comm.max(static_cast<double>(bad)) > 0)
      throw std::runtime_error("tms::distributed: a particle position is NaN or infinite; the run is numerically "
                               "unstable (a time step too large for the contact stiffness or an invalid input)");
    std::sort(coordinates.begin(), coordinates.end());
    const int ranks = comm.size();
    const long long total = comm.sum(static_cast<long long>(coordinates.size()) * weight);
    double lo = comm.min(coordinates.empty() ? HUGE_VAL : coordinates.front());
    double hi = comm.max(coordinates.empty() ? -HUGE_VAL : coordinates.back());
    if (total == 0) lo = hi = 0.0;
    // Each cut k: the smallest position with at least (k + 1) total / ranks particles (weight) below it, to
    // within 2^-60 of the extent (bisection, all cuts at once: one reduction per round).
    std::vector<double> below(ranks > 1 ? ranks - 1 : 0, lo), above(below.size(), hi);
    std::vector<long long> target(below.size());
    for (std::size_t k = 0; k < target.size(); ++k) target[k] = (static_cast<long long>(k) + 1) * total / ranks;
    for (int round = 0; round < 60 && !below.empty(); ++round) {
      std::vector<long long> count(below.size());
      std::vector<double> mid(below.size());
      for (std::size_t k = 0; k < below.size(); ++k) {
        mid[k] = 0.5 * (below[k] + above[k]);
        count[k] = (std::lower_bound(coordinates.begin(), coordinates.end(), mid[k]) - coordinates.begin()) * weight;
      }
      count = comm.sum(count);
      for (std::size_t k = 0; k < below.size(); ++k) (count[k] < target[k] ? below[k] : above[k]) = mid[k];
    }
    return SlabDecomposition(axis, above, ghost_width);
  }

  int axis() const { return axis_; }
  int ranks() const { return static_cast<int>(cuts_.size()) + 1; }
  const std::vector<double>& cuts() const { return cuts_; }
  double ghost_width() const { return width_; }

  // The slab of rank r, [lower, upper).
  double lower(int r) const { return r == 0 ? -HUGE_VAL : cuts_[r - 1]; }
  double upper(int r) const { return r + 1 == ranks() ? HUGE_VAL : cuts_[r]; }

  // The rank that owns a particle at coordinate a.
  int owner(double a) const { return static_cast<int>(std::upper_bound(cuts_.begin(), cuts_.end(), a) - cuts_.begin()); }
  // The ranks that hold it (owner or ghost): [first, last), a contiguous range. held_by(a, r) is
  // fl(a + w) >= cut[r-1] and fl(a - w) < cut[r]: exactly the ranks counted here.
  void holders(double a, int& first, int& last) const {
    first = static_cast<int>(std::upper_bound(cuts_.begin(), cuts_.end(), a - width_) - cuts_.begin());
    last = static_cast<int>(std::upper_bound(cuts_.begin(), cuts_.end(), a + width_) - cuts_.begin()) + 1;
  }
  // Particle at a lies within rank r's slab or its ghost layer.
  bool held_by(double a, int r) const { return a + width_ >= lower(r) && a - width_ < upper(r); }

 private:
  int axis_ = 0;
  std::vector<double> cuts_;
  double width_ = 0;
};

// Balance::measured_cost's weight of each of this rank's `owned` particles: 1024 x its compute time per
// particle (compute_seconds over owned) over the mean of every rank's, at least 1; 1 while no rank has
// measured anything (the start). The times are summed as integer microseconds, so that every rank sees
// the same totals. Collective.
inline long long measured_cost_weight(const Communicator& comm, double compute_seconds, std::size_t owned) {
  const long long mine = std::llround(compute_seconds * 1e6);
  const long long all = comm.sum(mine), particles = comm.sum(static_cast<long long>(owned));
  if (all <= 0 || owned == 0) return 1;
  const double per_particle = static_cast<double>(mine) / static_cast<double>(owned);
  const double mean = static_cast<double>(all) / static_cast<double>(particles);
  return std::max(1LL, std::llround(1024.0 * per_particle / mean));
}

// The starting sample (root's particles): its largest radius and the axis of its longest extent
// (0: x, 1: y, 2: z), which the slabs cut across unless told otherwise.
struct SampleExtent {
  double largest_radius = 0;
  int longest_axis = 0;
};
inline SampleExtent sample_extent(const ParticleSet& p) {
  SampleExtent e;
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t k = 0; k < p.size(); ++k) {
    e.largest_radius = std::max(e.largest_radius, p.radius[k]);
    const Vec3 x = p.position[k];
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  const Vec3 d = hi - lo;
  e.longest_axis = d.x >= d.y && d.x >= d.z ? 0 : (d.y >= d.z ? 1 : 2);
  return e;
}
// Refuses a radius that is not finite and > 0, named by global id (a rank's Simulation would name its
// local index).
inline void check_radii(const ParticleSet& p) {
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!(p.radius[k] > 0) || !std::isfinite(p.radius[k]))
      throw std::invalid_argument("tms::distributed: particle " + std::to_string(k) + " has radius " +
                                  std::to_string(p.radius[k]) + " m; radii must be finite and > 0");
}

// The coordinate of a position along an axis (0: x, 1: y, 2: z).
template <class V>
double along(const V& x, int axis) {
  return axis == 0 ? x.x : (axis == 1 ? x.y : x.z);
}

}  // namespace tms::distributed
