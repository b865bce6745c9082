// tms/sample/packing.hpp: green bodies by a force-biased packing algorithm (MODEL.md 6, paper
// section 2.4): random placement in a container, iterative rearrangement that removes the overlaps at
// the target packing fraction, then every radius scaled up (1.015 by default) to create the initial
// contacts. The relaxation runs on a backend; see docs/green_body.md for the algorithm and its numbers.
//
// Algorithm (each iteration, every particle at once, deterministic):
//   1. for every listed pair with overlap delta_ij = R_i + R_j - |x_j - x_i| > 0, the push
//      delta_ij n_ij is split between the two particles by volume (i moves by -R_j^3/(R_i^3+R_j^3) of it,
//      j by +R_i^3/(R_i^3+R_j^3)); each particle gathers its pushes into D_i in a fixed order (no atomics);
//   2. the step is  s_i = step * D_i + momentum * (last step of i), restarted from zero whenever the
//      steps work against the pushes (sum_i D_i . last step_i < 0, as FIRE does), capped at half a radius;
//   3. every particle is pushed back inside the container, shrunk by its *scaled* radius, so that the
//      final (scaled) spheres lie inside it.
// It stops when the largest overlap is below max_overlap * (R_i + R_j) (1e-4 by default). After the
// scaling, the largest overlap is then (s - 1 + 1e-4) / s = 1.49 % of the diameter for s = 1.015, and
// pairs closer than 1.5 % of a diameter become the contacts of the green body.
//
// Reproducible: the initial state comes from a counter-based generator (splitmix64 of the seed and the
// particle index), computed on the host, so every backend starts from the same numbers; the relaxation
// has no atomics and sums each particle's pushes in the order of the neighbour list.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/vec3.hpp"
#include "tms/neighbor/verlet_list.hpp"
#include "tms/sample/container.hpp"

namespace tms {

namespace detail {

// splitmix64 (Steele, Lea, Flood 2014): a bijective 64-bit mix. Counter-based use: the n-th number of a
// stream is a function of (seed, stream, n) alone, the same on every backend and thread count.
TMS_HD TMS_INLINE constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Uniform number in [0, 1) (53 random bits) for (seed, stream, counter).
TMS_HD TMS_INLINE constexpr double uniform01(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  const std::uint64_t h = splitmix64(splitmix64(seed ^ splitmix64(stream)) + counter);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// Streams of random numbers used by the samples (distinct so that no two uses share numbers).
inline constexpr std::uint64_t stream_position = 1;
inline constexpr std::uint64_t stream_radius = 2;
inline constexpr std::uint64_t stream_pore = 3;

}  // namespace detail

// What to generate. Defaults are the paper's green body (MODEL.md 6) except the container, which has
// no default: the paper's is Container::cylinder(11e-6, 22e-6) (1.16 million particles).
struct PackingSpec {
  Container container;
  double radius = 1e-7;            // R0 before scaling [m] (paper: diameter 0.2 um); the median if log-normal
  double log_sigma = 0.0;          // standard deviation of ln R; 0 = monodisperse
  double min_radius_ratio = 0.5;   // log-normal truncated to [min, max] * radius (redrawn outside)
  double max_radius_ratio = 2.0;
  double packing_fraction = 0.62;  // after scaling: sum of sphere volumes / container volume
  double radius_scale = 1.015;     // s: every radius multiplied by s after the relaxation (paper: 1.5 %)
  double max_overlap = 1e-4;       // stop when every overlap < max_overlap * (R_i + R_j), before scaling
  std::uint64_t seed = 1;
  std::size_t max_iterations = 200000;
  double step = 0.5;               // fraction of the gathered push applied per iteration
  double momentum = 0.97;          // fraction of the previous step carried over (0: steepest descent)
  double skin = 0.5;               // Verlet skin, in units of the largest radius
  // A second powder (two materials, tms/core/materials.hpp): this share of the solid volume is spheres
  // of radius second_radius (before scaling; monodisperse) with material id 1; 0: one powder.
  double second_volume_fraction = 0;
  double second_radius = 0;        // [m]
};

// What a generation did.
struct PackingReport {
  std::size_t particles = 0;
  std::size_t iterations = 0;
  std::size_t neighbor_builds = 0;
  std::size_t momentum_restarts = 0;
  double max_overlap = 0;          // largest overlap / (R_i + R_j) before scaling (< spec.max_overlap)
  double max_overlap_scaled = 0;   // largest overlap / (R_i + R_j) after scaling (paper: 1.48 %)
  double packing_fraction = 0;     // after scaling, sum of sphere volumes / container volume
};

// Radius-independent sizing: the cylinder (height = aspect * diameter) that holds `count` spheres of
// radius R0 at `packing_fraction` after scaling by `radius_scale` (volumes of the scaled spheres).
inline Container cylinder_for(std::size_t count, double radius, double packing_fraction = 0.62,
                              double radius_scale = 1.015, double height_over_diameter = 1.0) {
  const double rs = radius * radius_scale;
  const double volume = static_cast<double>(count) * 4.0 / 3.0 * std::numbers::pi * rs * rs * rs / packing_fraction;
  // V = pi a^2 (2 a k)  ->  a = cbrt(V / (2 pi k))
  const double a = std::cbrt(volume / (2.0 * std::numbers::pi * height_over_diameter));
  return Container::cylinder(a, 2.0 * a * height_over_diameter);
}

namespace detail {

inline void validate_packing_spec(const PackingSpec& s) {
  const char* who = "tms::generate_packing";
  s.container.validate(who);
  const auto need = [&](bool ok, const char* name, double v, const char* range) {
    if (!ok)
      throw std::invalid_argument(std::string(who) + ": PackingSpec." + name + " = " + std::to_string(v) +
                                  " is out of range; allowed: " + range);
  };
  need(s.radius > 0 && std::isfinite(s.radius), "radius", s.radius, "> 0 m");
  need(s.log_sigma >= 0 && s.log_sigma <= 1, "log_sigma", s.log_sigma, "0 <= log_sigma <= 1");
  need(s.min_radius_ratio > 0 && s.min_radius_ratio <= 1, "min_radius_ratio", s.min_radius_ratio, "(0, 1]");
  need(s.max_radius_ratio >= 1 && s.max_radius_ratio <= 10, "max_radius_ratio", s.max_radius_ratio, "[1, 10]");
  need(s.radius_scale >= 1 && s.radius_scale <= 1.2, "radius_scale", s.radius_scale, "[1, 1.2]");
  const double phi0 = s.packing_fraction / (s.radius_scale * s.radius_scale * s.radius_scale);
  need(s.packing_fraction > 0 && phi0 < 0.64, "packing_fraction", s.packing_fraction,
       "> 0, and packing_fraction / radius_scale^3 below random close packing (0.64)");
  need(s.max_overlap > 0 && s.max_overlap < 0.1, "max_overlap", s.max_overlap, "(0, 0.1)");
  need(s.step > 0 && s.step <= 1, "step", s.step, "(0, 1]");
  need(s.momentum >= 0 && s.momentum < 1, "momentum", s.momentum, "[0, 1)");
  need(s.skin > 0 && s.skin <= 2, "skin", s.skin, "(0, 2] (units of the largest radius)");
  need(s.max_iterations > 0, "max_iterations", static_cast<double>(s.max_iterations), ">= 1");
  need(s.radius * s.max_radius_ratio * s.radius_scale < s.container.inner_size(), "radius", s.radius,
       "a (scaled, largest) sphere must fit inside the container");
  need(s.second_volume_fraction >= 0 && s.second_volume_fraction <= 0.9, "second_volume_fraction", s.second_volume_fraction,
       "[0, 0.9] (0: one powder)");
  if (s.second_volume_fraction > 0)
    need(s.second_radius > 0 && s.second_radius * s.radius_scale < s.container.inner_size(), "second_radius", s.second_radius,
         "> 0 m, and a (scaled) sphere of the second powder must fit inside the container");
}

// Interleaves the low 21 bits of three cell coordinates (Morton / Z order).
inline std::uint64_t morton3(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  const auto spread = [](std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffull;
    v = (v | v << 16) & 0x1f0000ff0000ffull;
    v = (v | v << 8) & 0x100f00f00f00f00full;
    v = (v | v << 4) & 0x10c30c30c30c30c3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
  };
  return spread(a) | spread(b) << 1 | spread(c) << 2;
}

// The particles' sizes before scaling, and their materials (0, or 1 for a second powder).
struct PackingSizes {
  std::vector<double> radius;
  std::vector<int> material;
};

// Radii before scaling: monodisperse, or a truncated log-normal (Box-Muller; particle i's k-th try uses
// the counters 2 (i + k 2^32) and that + 1 of the radius stream), drawn until the spheres' volume reaches
// phi0 V: the count is the one that brings the volume closest to the target. A second powder takes its
// share of that volume with spheres of its radius, after the first powder's.
inline PackingSizes packing_sizes(const PackingSpec& s) {
  const double phi0 = s.packing_fraction / (s.radius_scale * s.radius_scale * s.radius_scale);
  const double target = phi0 * s.container.volume();
  const double first = (1.0 - s.second_volume_fraction) * target, second = s.second_volume_fraction * target;
  const auto monodisperse = [](double volume, double radius, std::vector<double>& r, bool at_least_one) {
    const double n = std::round(volume / (4.0 / 3.0 * std::numbers::pi * radius * radius * radius));
    if (!(n >= (at_least_one ? 1 : 0)) || n > 2.0e9)
      throw std::invalid_argument("tms::generate_packing: the container holds " + std::to_string(n) +
                                  " particles of radius " + std::to_string(radius) + " m at this packing fraction; allowed: 1 to 2e9");
    r.insert(r.end(), static_cast<std::size_t>(n), radius);
  };
  PackingSizes out;
  std::vector<double>& r = out.radius;
  if (s.log_sigma == 0.0) {
    monodisperse(first, s.radius, r, true);
  } else {
    const double mu = std::log(s.radius);
    double volume = 0;
    for (std::uint64_t i = 0;; ++i) {
      double ri = 0;
      for (std::uint64_t k = 0;; ++k) {
        if (k == 1000)
          throw std::invalid_argument("tms::generate_packing: the truncation [min_radius_ratio, max_radius_ratio] "
                                      "rejects almost every log-normal draw");
        const double u1 = uniform01(s.seed, stream_radius, 2 * (i + (k << 32)));
        const double u2 = uniform01(s.seed, stream_radius, 2 * (i + (k << 32)) + 1);
        // Box-Muller
        const double g = std::sqrt(-2.0 * std::log1p(-u1)) * std::cos(2.0 * std::numbers::pi * u2);
        ri = std::exp(mu + s.log_sigma * g);
        if (ri >= s.min_radius_ratio * s.radius && ri <= s.max_radius_ratio * s.radius) break;
      }
      const double vi = 4.0 / 3.0 * std::numbers::pi * ri * ri * ri;
      if (volume + 0.5 * vi > first) break;
      volume += vi;
      r.push_back(ri);
      if (r.size() > 2000000000u) throw std::invalid_argument("tms::generate_packing: more than 2e9 particles");
    }
    if (r.empty()) throw std::invalid_argument("tms::generate_packing: the container holds no particle");
  }
  out.material.assign(r.size(), 0);
  if (s.second_volume_fraction > 0) {
    monodisperse(second, s.second_radius, r, true);
    out.material.resize(r.size(), 1);
  }
  return out;
}

// For every listed pair (i, j), at radii f R: delta = f (R_i + R_j) - |x_j - x_i|;
// push = delta n / (R_i^3 + R_j^3) and ratio = delta / (f (R_i + R_j)) where delta > 0 (else 0 and 0).
// Returns the largest ratio (0 without overlaps). Coincident centres get the direction +x (the random
// placement cannot produce them, but the step must stay finite).
template <class B>
double packing_pair_pass(const B& backend, const VerletList<B>& list, const Vec3* x, const double* r, double f,
                         typename B::template vector<Vec3>& pair_push,
                         typename B::template vector<double>& pair_ratio) {
  const PairListView pl = list.view();
  pair_push.resize(pl.pair_count);
  pair_ratio.resize(pl.pair_count);
  Vec3* push = raw(pair_push);
  double* ratio = raw(pair_ratio);
  parallel_for(backend, pl.pair_count, TMS_LAMBDA(std::size_t p) {
    const int i = pl.first[p], j = pl.second[p];
    const Vec3 dx = x[j] - x[i];
    const double sum = f * (r[i] + r[j]), dist2 = norm2(dx);
    if (dist2 >= sum * sum) {  // apart (most listed pairs): no square root
      ratio[p] = 0.0;
      push[p] = Vec3{};
      return;
    }
    const double dist = std::sqrt(dist2), delta = sum - dist;
    ratio[p] = delta / sum;
    const Vec3 nrm = dist > 1e-12 * sum ? dx / dist : Vec3{1, 0, 0};
    push[p] = (delta / (r[i] * r[i] * r[i] + r[j] * r[j] * r[j])) * nrm;
  });
  if (pl.pair_count == 0) return 0.0;
  return reduce_max(backend, pl.pair_count, TMS_LAMBDA(std::size_t p) { return ratio[p]; });
}

}  // namespace detail

// Generates a green body on `backend`: positions, (scaled) radii and materials (1 for the second
// powder's particles); the other fields take ParticleSet::complete()'s defaults (at rest, 298.15 K, no
// flags). Throws
// std::invalid_argument for a bad spec and std::runtime_error if the overlaps are not removed within
// max_iterations (packing fraction too close to jamming for the container).
template <Backend B>
ParticleSet generate_packing(const B& backend, const PackingSpec& spec, PackingReport* report = nullptr) {
  detail::validate_packing_spec(spec);
  detail::PackingSizes sizes = detail::packing_sizes(spec);
  std::vector<double> radius_host = std::move(sizes.radius);
  std::vector<int> material_host = std::move(sizes.material);
  const std::size_t n = radius_host.size();
  const Container box = spec.container;
  const double scale = spec.radius_scale;

  // Initial positions on the host: the same numbers on every backend.
  std::vector<Vec3> position_host(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t c = 3 * static_cast<std::uint64_t>(i);
    position_host[i] = box.point(detail::uniform01(spec.seed, detail::stream_position, c),
                                 detail::uniform01(spec.seed, detail::stream_position, c + 1),
                                 detail::uniform01(spec.seed, detail::stream_position, c + 2), scale * radius_host[i]);
  }
  double rmax = 0;
  for (double r : radius_host) rmax = std::max(rmax, r);
  // Particles in Morton order of their starting cell: neighbours sit close in memory, which the pair
  // and gather kernels reward (about twice faster on the host at 1e5 particles).
  {
    Vec3 lo = position_host.empty() ? Vec3{} : position_host[0];
    for (const Vec3& x : position_host) lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    std::vector<std::pair<std::uint64_t, std::uint32_t>> key(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 u = (position_host[i] - lo) / (2.0 * rmax);
      key[i] = {detail::morton3(static_cast<std::uint32_t>(u.x), static_cast<std::uint32_t>(u.y),
                                static_cast<std::uint32_t>(u.z)),
                static_cast<std::uint32_t>(i)};
    }
    std::sort(key.begin(), key.end());
    std::vector<Vec3> xs(n);
    std::vector<double> rs(n);
    std::vector<int> ms(n);
    for (std::size_t k = 0; k < n; ++k) {
      xs[k] = position_host[key[k].second];
      rs[k] = radius_host[key[k].second];
      ms[k] = material_host[key[k].second];
    }
    position_host.swap(xs);
    radius_host.swap(rs);
    material_host.swap(ms);
  }
  // The skin must also cover the growth of the radii, so that the final list holds the scaled contacts.
  const double skin = std::max(spec.skin * rmax, 2.5 * (scale - 1.0) * rmax);

  using vec_vec3 = typename B::template vector<Vec3>;
  using vec_double = typename B::template vector<double>;
  vec_vec3 position, last_step, push;
  vec_double radius;
  from_host(backend, position_host, position);
  from_host(backend, radius_host, radius);
  from_host(backend, std::vector<Vec3>(n), last_step);
  from_host(backend, std::vector<Vec3>(n), push);
  vec_vec3 pair_push;     // delta n / (R_i^3 + R_j^3) per listed pair
  vec_double pair_ratio;  // delta / (R_i + R_j) per listed pair (0 for a gap)

  VerletList<B> list;
  Vec3* x = raw(position);
  Vec3* v = raw(last_step);
  Vec3* d = raw(push);
  const double* r = raw(radius);

  double step = spec.step;  // adapted: halved at each restart, regrown by 10 % after 5 calm iterations
  const double momentum = spec.momentum;
  std::size_t calm = 0;
  const double tolerance = spec.max_overlap;
  std::size_t iterations = 0, restarts = 0;
  double max_ratio = 0;
  bool converged = false;
  list.build(backend, x, r, n, skin);
  for (;; ++iterations) {
    if (list.needs_rebuild(backend, x, n)) list.build(backend, x, r, n, skin);
    max_ratio = detail::packing_pair_pass(backend, list, x, r, 1.0, pair_push, pair_ratio);
    if (max_ratio < tolerance) {
      converged = true;
      break;
    }
    if (iterations == spec.max_iterations) break;
    const PairListView pl = list.view();
    const Vec3* pp = raw(pair_push);
    // 1. gather the pushes: row of i (i is first: moves against n), then the pairs where i is second.
    parallel_for(backend, n, TMS_LAMBDA(std::size_t ii) {
      const int i = static_cast<int>(ii);
      Vec3 sum{};
      for (int k = pl.offsets[i]; k < pl.offsets[i + 1]; ++k) {
        const double rj = r[pl.second[k]];
        sum -= (rj * rj * rj) * pp[k];
      }
      const double ri3 = r[i] * r[i] * r[i];
      for (int k = pl.reverse_offsets[i]; k < pl.reverse_offsets[i + 1]; ++k) sum += ri3 * pp[pl.reverse_pairs[k]];
      d[ii] = sum;
    });
    // 2. momentum restart when the last steps work against the pushes (FIRE's power test).
    const double power = reduce_sum(backend, n, TMS_LAMBDA(std::size_t i) { return dot(d[i], v[i]); });
    double carry = momentum;
    if (power < 0) {  // overshoot: restart from rest with a smaller step (FIRE's adaptation)
      carry = 0.0;
      step = std::max(0.5 * step, 1e-3 * spec.step);
      calm = 0;
      ++restarts;
    } else if (++calm > 5) {
      step = std::min(1.1 * step, spec.step);
    }
    // 3. move, capped at half a radius per iteration, and push back inside the container.
    parallel_for(backend, n, TMS_LAMBDA(std::size_t i) {
      Vec3 s = step * d[i] + carry * v[i];
      const double cap = 0.5 * r[i], len = norm(s);
      if (len > cap) s = (cap / len) * s;
      const Vec3 xi = x[i];
      const Vec3 xn = box.push_inside(xi + s, scale * r[i]);
      v[i] = xn - xi;
      x[i] = xn;
    });
  }
  if (!converged)
    throw std::runtime_error("tms::generate_packing: the largest overlap is still " + std::to_string(max_ratio) +
                             " (R_i + R_j) after " + std::to_string(iterations) +
                             " iterations (max_overlap = " + std::to_string(tolerance) +
                             "); lower packing_fraction (too close to jamming for this container?) or raise "
                             "max_iterations");

  // Scale the radii; measure the scaled overlaps on a fresh list.
  list.build(backend, x, r, n, skin);
  const double scaled_ratio = detail::packing_pair_pass(backend, list, x, r, scale, pair_push, pair_ratio);

  ParticleSet out;
  out.position = to_host(backend, position);
  out.radius = radius_host;
  out.material = material_host;
  double volume = 0;
  for (double& ri : out.radius) {
    ri *= scale;
    volume += 4.0 / 3.0 * std::numbers::pi * ri * ri * ri;
  }
  out.complete();
  if (report != nullptr) {
    report->particles = n;
    report->iterations = iterations;
    report->neighbor_builds = list.build_count();
    report->momentum_restarts = restarts;
    report->max_overlap = max_ratio;
    report->max_overlap_scaled = scaled_ratio;
    report->packing_fraction = volume / box.volume();
  }
  return out;
}


}  // namespace tms
