// benchmarks/bench_common.hpp: what every benchmark case shares: the packed beds, a backend with a
// thread count, and the timed loop over simulation steps (wall time around a backend fence).
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>
#include <string>

#include "packed_bed.hpp"

namespace tms::bench {

// The shared packed bed of n particles (20000 or 100000).
inline tms::ParticleSet packed_bed(std::size_t n) {
  return load_packed_bed(data_dir() + "/packed-bed-" + std::to_string(n / 1000) + "k.txt");
}

// A backend instance; `threads` sets the OpenMP thread count where the backend has one.
template <class B>
B backend_with(int threads) {
  B backend{};
  if constexpr (requires { backend.threads; }) backend.threads = threads;
  (void)threads;
  return backend;
}

// Times `steps` steps of `sim` per iteration and reports particle_steps_per_s.
template <class Sim>
void time_steps(benchmark::State& state, Sim& sim, std::size_t steps = 10) {
  sim.run(3);  // warm: first kernels, regimes decided
  tms::fence(sim.backend());
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(steps);
    tms::fence(sim.backend());
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt / static_cast<double>(steps));
    seconds += dt;
  }
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(steps) * static_cast<double>(sim.size()) * static_cast<double>(state.iterations()) / seconds);
}

// Times one call of `once` (a kernel of `sim`) per iteration, around a backend fence.
template <class Sim, class F>
void time_repeated(benchmark::State& state, Sim& sim, F&& once) {
  once();
  tms::fence(sim.backend());
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    once();
    tms::fence(sim.backend());
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt);
    seconds += dt;
  }
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(sim.size()) * static_cast<double>(state.iterations()) / seconds);
}

}  // namespace tms::bench
