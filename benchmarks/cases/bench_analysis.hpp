// The host observables of a series row at scale (tms/analysis/, host only):
//   BM_SampleDimensions_Host/N: the sample's height and mid-height diameter from the k most extreme
//   particles (tms::sample_dimensions), on the 100k packed bed stacked N / 100k times along its axis
//   (N = 1.2M: the paper's size).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "tms/benchmark/packed_bed.hpp"
#include "tms/benchmark/timing.hpp"
#include "tms/analysis/shrinkage.hpp"

namespace tms_bench_analysis {

// The shared 100k bed, repeated `copies` times along z (each copy shifted by the bed's height).
inline tms::ParticleSet stacked_bed(int copies) {
  const tms::ParticleSet bed = tms::bench::packed_bed(100000);
  double zlo = bed.position[0].z, zhi = zlo, rmax = 0;
  for (std::size_t i = 0; i < bed.size(); ++i)
    zlo = std::min(zlo, bed.position[i].z), zhi = std::max(zhi, bed.position[i].z), rmax = std::max(rmax, bed.radius[i]);
  tms::ParticleSet out;
  for (int c = 0; c < copies; ++c)
    for (std::size_t i = 0; i < bed.size(); ++i)
      out.add(bed.position[i] + tms::Vec3{0, 0, c * (zhi - zlo + 2 * rmax)}, bed.radius[i]);
  out.complete();
  return out;
}

inline void sample_dimensions(benchmark::State& state) {
  const tms::ParticleSet p = stacked_bed(static_cast<int>(state.range(0) / 100000));
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tms::sample_dimensions(p));
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt);
    seconds += dt;
  }
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(p.size()) * static_cast<double>(state.iterations()) / seconds);
}

}  // namespace tms_bench_analysis

#if defined(TMS_BENCH_BACKEND) && !defined(__CUDACC__)
namespace tms_bench_analysis {
inline const bool registered = [] {
  benchmark::RegisterBenchmark("BM_SampleDimensions_Host", &sample_dimensions)
      ->Arg(100000)
      ->Arg(1200000)
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  return true;
}();
}  // namespace tms_bench_analysis
#endif
