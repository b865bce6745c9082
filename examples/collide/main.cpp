// tms-collide: a cloud of spinning spheres colliding under Hertz-Mindlin with friction, the
// foundation's demonstration. Prints a summary line: steps, contacts, energy dissipated, and the
// drift of linear and angular momentum (round-off only).
//
//   build/bin/tms-collide [particles=4000] [steps=2000] [threads=0]
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>

namespace {
// splitmix64, so that the cloud is the same on every machine
double uniform(std::uint64_t& s, double a, double b) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return a + (b - a) * static_cast<double>(z >> 11) * 0x1.0p-53;
}
long arg(int argc, char** argv, int k, long fallback) {
  if (argc <= k) return fallback;
  char* end = nullptr;
  const long v = std::strtol(argv[k], &end, 10);
  if (*end != '\0' || v < 0) {
    std::fprintf(stderr, "tms-collide: argument %d must be a non-negative integer, got '%s'\n", k, argv[k]);
    std::exit(2);
  }
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  const long n = arg(argc, argv, 1, 4000), steps = arg(argc, argv, 2, 2000), threads = arg(argc, argv, 3, 0);
  if (n < 2) {
    std::fprintf(stderr, "tms-collide: need at least 2 particles\n");
    return 2;
  }
  // Glass beads of 1 mm diameter on a jittered lattice, moving at up to 1 m/s and spinning.
  const double R = 0.5e-3;
  std::uint64_t seed = 2026;
  tms::ParticleSet cloud;
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
  for (int k = 0; k < side && cloud.size() < std::size_t(n); ++k)
    for (int j = 0; j < side && cloud.size() < std::size_t(n); ++j)
      for (int i = 0; i < side && cloud.size() < std::size_t(n); ++i)
        cloud.add({2.6 * R * i, 2.6 * R * j, 2.6 * R * k}, R * uniform(seed, 0.85, 1.15),
                  {uniform(seed, -1, 1), uniform(seed, -1, 1), uniform(seed, -1, 1)},
                  {uniform(seed, -1, 1) / R, uniform(seed, -1, 1) / R, uniform(seed, -1, 1) / R});

  const auto law = tms::HertzMindlin::make(/*E*/ 6.3e10, /*nu*/ 0.22, /*e*/ 0.7, /*mu*/ 0.3);
  tms::SimulationConfig cfg;
  cfg.density = 2500;     // glass
  cfg.time_step = 2e-7;   // ~1/30 of the Hertz contact time at 1 m/s
  tms::Simulation<tms::OpenMP, tms::HertzMindlin> sim(tms::OpenMP{int(threads)}, cloud, law, {}, cfg);

  const double E0 = sim.kinetic_energy();
  const tms::Vec3 P0 = sim.linear_momentum(), L0 = sim.angular_momentum();
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(static_cast<std::size_t>(steps));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t touching = 0;
  for (const auto& c : sim.contacts()) touching += c.active;
  const double E1 = sim.kinetic_energy();
  const tms::Vec3 P1 = sim.linear_momentum(), L1 = sim.angular_momentum();
  std::printf("tms-collide: %ld spheres, %ld steps of %.1e s on %s (%d threads) in %.2f s (%.3g particle-steps/s); "
              "%zu contacts now, %zu neighbour builds; kinetic energy %.4g -> %.4g J (%.1f %% dissipated); "
              "|dP| = %.2e kg m/s, |dL| = %.2e kg m^2/s\n",
              n, steps, cfg.time_step, tms::OpenMP::name, tms::OpenMP{int(threads)}.thread_count(), wall,
              double(n) * double(steps) / wall, touching, sim.neighbor_builds(), E0, E1, 100 * (1 - E1 / E0),
              tms::norm(P1 - P0), tms::norm(L1 - L0));
  return 0;
}
