// The custom model's step timed on the shared 20k packed bed (tms::bench, Google Benchmark), beside
// the library's Hertz-Mindlin on the same bed: what the bridge, the rolling couple and its wider
// neighbour reach cost.   TMS_DATA_DIR=<folder with packed-bed-20k.txt> ./bench_custom_model
#include <benchmark/benchmark.h>

#include <tms/backend/openmp.hpp>
#include <tms/benchmark/packed_bed.hpp>
#include <tms/benchmark/timing.hpp>
#include <tms/tms.hpp>

#include "../custom_model.hpp"

namespace {

tms::SimulationConfig bench_config() {
  tms::SimulationConfig config;
  config.time_step = 1e-3;     // [s]
  config.mass_scale = 1.8e19;  // the paper's mass scaling: the bed barely moves while it is timed
  return config;
}

void BM_Step_HertzMindlin(benchmark::State& state) {
  tms::Simulation<tms::OpenMP, tms::HertzMindlin> sim(tms::OpenMP{}, tms::bench::packed_bed(20000),
                                                      tms::HertzMindlin::make(3.8e11, 0.23, 0.5), {}, bench_config());
  tms::bench::time_steps(state, sim);
}

void BM_Step_CapillaryBridge(benchmark::State& state) {
  const tms::ParticleSet bed = tms::bench::packed_bed(20000);
  custom::CapillaryBridge<>::Params law;
  law.elastic = tms::HertzMindlin::make(3.8e11, 0.23, 0.5);
  law.bridge_volume = 1e-3 * 4.0 / 3.0 * 3.14159265358979323846 * std::pow(bed.radius[0], 3);
  law.rolling_viscosity = 1e-20;
  tms::Simulation<tms::OpenMP, custom::CapillaryBridge<>> sim(tms::OpenMP{}, bed, law, {}, bench_config());
  tms::bench::time_steps(state, sim);
}

}  // namespace

BENCHMARK(BM_Step_HertzMindlin)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_CapillaryBridge)->UseManualTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
