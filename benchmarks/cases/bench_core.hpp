// Foundation benchmarks on the shared packed beds (../shared/data, 20k and 100k jammed cylinders):
//   BM_NeighborBuild_VerletList/N/threads  one cell-grid + half Verlet list build
//   BM_MechanicsStep_HertzMindlin/N/threads one Hertz-Mindlin step (pair kernel + gather/integrate)
// Counter particle_steps_per_s = N x iterations / wall time, timed around a backend fence.
// threads: OpenMP threads (0 on the CUDA backend).
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "tms/benchmark/packed_bed.hpp"
#include "tms/benchmark/timing.hpp"
#include "tms/contact/hertz_mindlin.hpp"
#include "tms/core/simulation.hpp"

namespace tms_bench_core {

using tms::bench::backend_with;
using tms::bench::packed_bed;

template <class B>
void neighbor_build(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const B backend = backend_with<B>(static_cast<int>(state.range(1)));
  const tms::ParticleSet p = packed_bed(n);
  typename B::template vector<tms::Vec3> x;
  typename B::template vector<double> r;
  tms::from_host(backend, p.position, x);
  tms::from_host(backend, p.radius, r);
  tms::VerletList<B> list;
  const double skin = 0.25 * p.radius[0];
  list.build(backend, tms::raw(x), tms::raw(r), n, skin);
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    list.build(backend, tms::raw(x), tms::raw(r), n, skin);
    tms::fence(backend);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt);
    seconds += dt;
  }
  state.counters["pairs"] = static_cast<double>(list.pair_count());
  state.counters["particles_per_s"] = benchmark::Counter(static_cast<double>(n) * state.iterations() / seconds);
}

template <class B>
void mechanics_step(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const B backend = backend_with<B>(static_cast<int>(state.range(1)));
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;
  cfg.mass_scale = 1.8e19;  // the paper's mass scaling: the bed barely moves, as in a green body
  cfg.guard_interval = 0;
  tms::Simulation<B, tms::HertzMindlin> sim(backend, packed_bed(n), tms::HertzMindlin::make(3.8e11, 0.23, 0.1), {}, cfg);
  tms::bench::time_steps(state, sim);
}

}  // namespace tms_bench_core

#if defined(TMS_BENCH_BACKEND)
namespace tms_bench_core {
inline const bool registered = [] {
  for (auto* b : {benchmark::RegisterBenchmark("BM_NeighborBuild_VerletList", &neighbor_build<TMS_BENCH_BACKEND>),
                  benchmark::RegisterBenchmark("BM_MechanicsStep_HertzMindlin", &mechanics_step<TMS_BENCH_BACKEND>)}) {
#if defined(__CUDACC__)
    b->Args({20000, 0})->Args({100000, 0});
#else
    b->Args({20000, 1})->Args({20000, 2})->Args({100000, 1})->Args({100000, 2});
#endif
    b->UseManualTime()->Unit(benchmark::kMillisecond);
  }
  return true;
}();
}  // namespace tms_bench_core
#endif
