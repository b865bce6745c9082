// Green-body generation (tms/sample/packing.hpp, MODEL.md 6): the paper's cylinder (height = diameter,
// R0 = 0.1 um, packing fraction 0.62 after scaling by 1.015) at N particles, default spec, seed 1.
//   BM_Packing_Cylinder/N   one generate_packing call, timed around a backend fence
// Counters: relaxation iterations, neighbour-list builds, particles_per_s = N / time and
// particle_iterations_per_s = N x iterations / time. N = 10k and 100k; on the GPU also the paper's
// 1.16 million. One iteration each (a generation takes seconds).
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>
#include <string_view>

#include "tms/sample/packing.hpp"

namespace tms_bench_packing {

template <class B>
void cylinder(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const B backend{};
  tms::PackingSpec spec;
  spec.container = tms::cylinder_for(n, spec.radius, spec.packing_fraction, spec.radius_scale);
  tms::PackingReport report;
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const tms::ParticleSet p = tms::generate_packing(backend, spec, &report);
    tms::fence(backend);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(p.position.data());
    state.SetIterationTime(dt);
    seconds += dt;
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["particles"] = static_cast<double>(report.particles);
  state.counters["iterations"] = static_cast<double>(report.iterations);
  state.counters["neighbor_builds"] = static_cast<double>(report.neighbor_builds);
  state.counters["max_overlap_scaled"] = report.max_overlap_scaled;
  state.counters["particles_per_s"] = benchmark::Counter(static_cast<double>(report.particles) * runs / seconds);
  state.counters["particle_iterations_per_s"] =
      benchmark::Counter(static_cast<double>(report.particles) * static_cast<double>(report.iterations) * runs / seconds);
}

}  // namespace tms_bench_packing

#if defined(TMS_BENCH_BACKEND)
namespace {
[[maybe_unused]] const bool tms_bench_packing_registered = [] {
  auto* b = benchmark::RegisterBenchmark("BM_Packing_Cylinder", tms_bench_packing::cylinder<TMS_BENCH_BACKEND>);
  b->Arg(10000)->Arg(100000);
  if (std::string_view(TMS_BENCH_BACKEND::name) == "cuda") b->Arg(1160000);  // the paper's green body
  b->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
  return true;
}();
}  // namespace
#endif
