// tests/support/clouds.hpp: deterministic test inputs: pseudo-random numbers and clouds of colliding
// polydisperse spheres (shared by the backend suites and the MPI suite).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include <tms/core/particles.hpp>
#include <tms/core/vec3.hpp>

namespace tms_test {

// Deterministic pseudo-random numbers for test inputs (splitmix64).
struct Rng {
  std::uint64_t s;
  double uniform() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
};

// A dilute cloud of polydisperse spheres with random velocities and spins in a cube, no overlaps.
inline tms::ParticleSet random_cloud(std::size_t n, double R, std::uint64_t seed, double fill = 0.25) {
  Rng rng{seed};
  tms::ParticleSet ps;
  const double L = std::cbrt(n * 4.0 / 3.0 * std::numbers::pi * R * R * R / fill);
  while (ps.size() < n) {
    const double r = R * rng.uniform(0.7, 1.3);
    const tms::Vec3 x{rng.uniform(0, L), rng.uniform(0, L), rng.uniform(0, L)};
    bool free = true;
    for (std::size_t k = 0; k < ps.size() && free; ++k) free = tms::norm(ps.position[k] - x) > ps.radius[k] + r;
    if (!free) continue;
    ps.add(x, r, {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)},
           {rng.uniform(-1, 1) / R, rng.uniform(-1, 1) / R, rng.uniform(-1, 1) / R});
  }
  return ps;
}

// n spheres on a jittered cubic lattice (spacing 3R, no overlaps) with random velocities and spins:
// a quick way to a large colliding system.
inline tms::ParticleSet lattice_cloud(std::size_t n, double R, std::uint64_t seed) {
  Rng rng{seed};
  tms::ParticleSet ps;
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
  for (int k = 0; k < side && ps.size() < n; ++k)
    for (int j = 0; j < side && ps.size() < n; ++j)
      for (int i = 0; i < side && ps.size() < n; ++i)
        ps.add({(3 * i + rng.uniform(-0.15, 0.15)) * R, (3 * j + rng.uniform(-0.15, 0.15)) * R,
                (3 * k + rng.uniform(-0.15, 0.15)) * R},
               R * rng.uniform(0.7, 1.3), {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)},
               {rng.uniform(-1, 1) / R, rng.uniform(-1, 1) / R, rng.uniform(-1, 1) / R});
  return ps;
}

}  // namespace tms_test
