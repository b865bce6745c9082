// BM_TmsStep_TmsContact/N/threads: one full TMS step on a packed bed: the TMS contact law with regime
// switching (Hertz-Mindlin, sintering, sintering plus repulsion; implicit sintering viscosity) plus
// conduction through every contact with the alumina correlations, dt = 1e-3 s, S_m = 1.8e19.
// The temperature rises linearly with height from T_min - 30 K to T_min + 30 K, so the bed holds
// contacts of every regime and conduction moves the T_min front (contacts switch during the run).
// Counter particle_steps_per_s = N x steps / wall time, timed around a backend fence. threads: OpenMP
// threads (0 for the CUDA backend: the GPU).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "bench_common.hpp"
#include "tms/contact/tms_law.hpp"
#include "tms/sample/packing.hpp"
#include "tms/core/simulation.hpp"
#include "tms/thermal/conduction.hpp"
#include "tms/thermal/heat_model.hpp"
#include "tms/thermal/properties.hpp"

namespace tms_bench_sintering {

template <class B>
void tms_step(benchmark::State& state) {
  using Law = tms::TmsContact<>;
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction>;
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  // The shared beds for 20k and 100k; larger sizes (the paper's 1.16M) are generated green bodies.
  tms::ParticleSet bed;
  if (n <= 100000) {
    bed = tms::bench::packed_bed(n);
  } else {
    tms::PackingSpec spec;
    spec.container = tms::cylinder_for(n, spec.radius);
    bed = tms::generate_packing(tms::bench::backend_with<B>(threads), spec);
  }
  const Law::Params law = Law::make();
  const double T_min = law.selector.minimum_temperature;
  double z_lo = bed.position[0].z, z_hi = z_lo;
  for (const tms::Vec3& x : bed.position) z_lo = std::min(z_lo, x.z), z_hi = std::max(z_hi, x.z);
  bed.complete();
  for (std::size_t i = 0; i < bed.size(); ++i)
    bed.temperature[i] = T_min - 30.0 + 60.0 * (bed.position[i].z - z_lo) / (z_hi - z_lo);

  Heat::Params heat;
  heat.mechanism<tms::Conduction>().length_scaling = 1.21e-6;  // S_l of the paper's 22 um sample
  tms::SimulationConfig config;
  config.time_step = 1e-3;
  config.mass_scale = 1.8e19;
  const B backend = tms::bench::backend_with<B>(threads);
  tms::Simulation<B, Law, Heat> sim(backend, bed, law, heat, config);
  tms::bench::time_steps(state, sim, 1);
  const tms::RegimeCounts regimes = tms::count_regimes(sim.contacts());
  state.counters["contacts_elastic"] = static_cast<double>(regimes.elastic);
  state.counters["contacts_sintering"] = static_cast<double>(regimes.sintering + regimes.sintering_repulsion);
}

}  // namespace tms_bench_sintering

#if defined(TMS_BENCH_BACKEND)
namespace tms_bench_sintering {
inline const bool registered = [] {
  benchmark::internal::Benchmark* b =
      benchmark::RegisterBenchmark("BM_TmsStep_TmsContact", &tms_step<TMS_BENCH_BACKEND>);
#if defined(__CUDACC__)
  b->Args({100000, 0})->Args({1160000, 0});
#else
  b->Args({100000, 1})->Args({100000, 2});
#endif
  b->UseManualTime()->Unit(benchmark::kMillisecond);
  return true;
}();
}  // namespace tms_bench_sintering
#endif
