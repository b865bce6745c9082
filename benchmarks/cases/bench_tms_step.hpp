// The full TMS step on a packed bed, whole and by kernel (issue 7's per-kernel breakdown):
//   BM_TmsStep_TmsContactGather/N/threads, BM_TmsStep_TmsContactFused/N/threads: one full step with each
//     schedule (tms/core/schedule.hpp): the TMS contact law with regime switching (Hertz-Mindlin,
//     sintering, sintering plus repulsion; implicit sintering viscosity) plus conduction through every
//     contact with the alumina correlations, dt = 1e-3 s, S_m = 1.8e19;
//   BM_TmsStep_TmsContact{Gather,Fused}_FloatOutputs: the same with the second storage layout
//     (tms::SoAFloatOutputs: force, torque and heat flow kept in single precision);
//   BM_TmsStep_TmsContactGather_HeatSubsteps: the gather step with heat on its own clock (tms::HeatSubsteps<32>,
//     as tms-fire runs it): the pass stores each contact's conductance, the heat step follows;
//   BM_RebuildCheck_VerletList: the largest-displacement reduction that decides a rebuild (every step);
//   BM_PairPass_TmsContact, BM_GatherPass_Leapfrog: the two passes of the gather schedule;
//   BM_FusedPass_TmsContact: the one pass of the fused schedule;
//   BM_SeriesRow_BackendReductions: what one series row of tms-fire measures (the sample's size, probe
//     temperatures, mean temperatures, contact sums, the local solid fraction, the kinetic energy),
//     reduced on the backend (tms/analysis/particle_sums.hpp, contact_sums.hpp);
//   BM_SeriesRow_HostDownload: the same from the particles downloaded to the host (the earlier way:
//     Simulation::particle_geometry and the host functions), contact sums still on the backend.
//   BM_FusedPass_<Law><Heat>_parts (CUDA, 1.16M): the fused pass with parts of the physics taken out, so
//     that the differences say what each part costs: NoForceNoHeat (the list walk, the neighbours' loads,
//     the geometry and the integration, no law), TmsContactNoHeat (the law, no conduction),
//     HertzMindlinConduction (every touching pair elastic: no Arrhenius factor, no sintering viscosity).
// The temperature rises linearly with height from T_min - 30 K to T_min + 30 K, so the bed holds
// contacts of every regime and conduction moves the T_min front (contacts switch during the run).
// N <= 100000: the shared beds; larger N (the paper's 1.16M): a generated green body.
// Counter particle_steps_per_s = N x steps / wall time, timed around a backend fence. threads: OpenMP
// threads (0 for the CUDA backend: the GPU).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <type_traits>

#include "support/temperature_ramp.hpp"
#include "tms/benchmark/packed_bed.hpp"
#include "tms/benchmark/timing.hpp"
#include "tms/analysis/contact_sums.hpp"
#include "tms/analysis/particle_sums.hpp"
#include "tms/analysis/profiles.hpp"
#include "tms/contact/no_force.hpp"
#include "tms/contact/tms_law.hpp"
#include "tms/sample/packing.hpp"
#include "tms/core/schedule.hpp"
#include "tms/core/simulation.hpp"
#include "tms/thermal/conduction.hpp"
#include "tms/thermal/heat_integration.hpp"
#include "tms/thermal/heat_model.hpp"
#include "tms/thermal/properties.hpp"

namespace tms_bench_sintering {

enum class Phase { step, rebuild_check, pair_pass, gather_pass, fused_pass, series_row_backend, series_row_download };

// The numbers of one series row (fire_app.hpp's observe), reduced on the backend.
template <class Sim>
double series_row_backend(const Sim& sim, double R0) {
  const tms::SampleDimensions d = tms::sample_dimensions(sim);
  const tms::TemperatureSums t = tms::temperature_sums(sim);
  const tms::ContactSums c = tms::contact_sums(sim);
  return d.volume + t.mean + t.outer_mean + tms::probe_average_temperature(sim, d.centre, 2 * R0) +
         tms::local_solid_fraction(sim, d.centre, 0.25 * d.diameter) + c.neck_ratio_sum + sim.kinetic_energy();
}
// The same from the downloaded particles and the host functions.
template <class Sim>
double series_row_download(const Sim& sim, double R0) {
  const tms::ParticleSet p = sim.particle_geometry();
  const tms::SampleDimensions d = tms::sample_dimensions(p);
  double ws = 0, ts = 0, so = 0;
  std::size_t no = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v = p.radius[i] * p.radius[i] * p.radius[i];
    ws += v, ts += v * p.temperature[i];
    if (p.flags[i] & tms::flag::outer) so += p.temperature[i], ++no;
  }
  const tms::ContactSums c = tms::contact_sums(sim);
  const double probe = 0.25 * d.diameter;
  return d.volume + ts / ws + (no ? so / static_cast<double>(no) : 0.0) + tms::probe_average(p, p.temperature, d.centre, 2 * R0) +
         tms::local_solid_fraction(p, tms::probe_lens_volume(sim, d.centre, probe), d.centre, probe) + c.neck_ratio_sum +
         sim.kinetic_energy();
}

using TmsLaw = tms::TmsContact<>;
using TmsHeat = tms::Heat<tms::AluminaProperties, tms::Conduction>;

// The law's parameters: the alumina defaults (MODEL.md 3.1), for Hertz-Mindlin the TMS law's elastic part.
template <class Law>
typename Law::Params law_params() {
  if constexpr (std::is_same_v<Law, TmsLaw>) return Law::make();
  else if constexpr (std::is_same_v<Law, tms::HertzMindlin>) return TmsLaw::make().elastic;
  else return {};
}

// SkinPercent: the Verlet skin in % of the largest radius (0: the library's default, 25 %). Law and
// Heat: the step's physics (the TMS law with conduction unless a breakdown variant takes a part out).
template <class B, class Schedule, Phase phase, int SkinPercent = 0, class Law = TmsLaw, class Heat = TmsHeat,
          class Storage = tms::SoA<>, class HeatIntegration = tms::HeatInPairPass>
void tms_step(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  tms::ParticleSet bed;
  if (n <= 100000) {
    bed = tms::bench::packed_bed(n);
  } else {
    tms::PackingSpec spec;
    spec.container = tms::cylinder_for(n, spec.radius);
    bed = tms::generate_packing(tms::bench::backend_with<B>(threads), spec);
  }
  const typename Law::Params law = law_params<Law>();
  const double T_min = TmsLaw::make().selector.minimum_temperature;
  tms_bench::ramp_temperature(bed, T_min - 30.0, T_min + 30.0);

  typename Heat::Params heat;
  if constexpr (Heat::has_pair_mechanisms)
    heat.template mechanism<tms::Conduction>().length_scaling = 1.21e-6;  // S_l of the paper's 22 um sample
  tms::SimulationConfig config;
  config.time_step = 1e-3;
  config.mass_scale = 1.8e19;
  if constexpr (SkinPercent > 0) {
    double rmax = 0;
    for (double r : bed.radius) rmax = std::max(rmax, r);
    config.skin = 0.01 * SkinPercent * rmax;
  }
  const B backend = tms::bench::backend_with<B>(threads);
  using Sim = tms::Simulation<B, Law, Heat, tms::Leapfrog, tms::VerletSearch, Schedule, Storage, HeatIntegration>;
  Sim sim(backend, bed, law, heat, config);
  if constexpr (phase == Phase::step) {
    tms::bench::time_steps(state, sim, 1);
  } else {
    sim.run(3);  // warm: first kernels, regimes decided
    auto once = [&] {
      if constexpr (phase == Phase::rebuild_check)
        benchmark::DoNotOptimize(sim.neighbor_list().needs_rebuild(sim.backend(), tms::raw(sim.arrays().position), n));
      else if constexpr (phase == Phase::pair_pass) sim.pair_kernel();
      else if constexpr (phase == Phase::gather_pass) sim.particle_kernel();
      else if constexpr (phase == Phase::series_row_backend) benchmark::DoNotOptimize(series_row_backend(sim, bed.radius[0]));
      else if constexpr (phase == Phase::series_row_download) benchmark::DoNotOptimize(series_row_download(sim, bed.radius[0]));
      else sim.fused_kernel();
    };
    tms::bench::time_repeated(state, sim, once);
  }
  if constexpr (requires(const typename Law::State& x) { x.regime; }) {
    const tms::RegimeCounts regimes = tms::count_regimes(sim.contacts());
    state.counters["contacts_elastic"] = static_cast<double>(regimes.elastic);
    state.counters["contacts_sintering"] = static_cast<double>(regimes.sintering + regimes.sintering_repulsion);
  }
  if constexpr (Sim::heat_substepped) state.counters["heat_substeps_per_step"] = sim.heat_substeps().mean();
  state.counters["bytes_per_particle"] = static_cast<double>(sim.memory_bytes()) / static_cast<double>(n);
  state.counters["neighbor_builds"] = static_cast<double>(sim.neighbor_builds());
  state.counters["steps"] = static_cast<double>(sim.step_count());
  state.SetLabel(std::string("schedule=") + Schedule::name + " launch=" +
                 std::to_string(Schedule::launch::threads_per_block) + "x" +
                 std::to_string(Schedule::launch::min_blocks_per_sm) +
                 " lanes=" + std::to_string(Schedule::launch::lanes_per_item));
}

}  // namespace tms_bench_sintering

#if defined(TMS_BENCH_BACKEND)
namespace tms_bench_sintering {
inline const bool registered = [] {
  using B = TMS_BENCH_BACKEND;
  using tms::GatherSchedule;
  // The backend's own fused schedule where it has one (CUDA: the tuned launch shape), else the plain one.
  using FusedSchedule = std::conditional_t<tms::default_schedule_t<B>::fused, tms::default_schedule_t<B>,
                                           tms::FusedSchedule>;
  auto add = [](const char* name, auto fn) {
    benchmark::internal::Benchmark* b = benchmark::RegisterBenchmark(name, fn);
#if defined(__CUDACC__)
    b->Args({100000, 0})->Args({1160000, 0});
#else
    b->Args({100000, 1})->Args({100000, 2});
#endif
    b->UseManualTime()->Unit(benchmark::kMillisecond);
  };
  add("BM_TmsStep_TmsContactGather", &tms_step<B, GatherSchedule, Phase::step>);
  add("BM_TmsStep_TmsContactFused", &tms_step<B, FusedSchedule, Phase::step>);
  // The second storage layout (tms/core/storage.hpp): the step's outputs in single precision.
  using FloatOutputs = tms::SoAFloatOutputs<>;
  add("BM_TmsStep_TmsContactGather_FloatOutputs", &tms_step<B, GatherSchedule, Phase::step, 0, TmsLaw, TmsHeat, FloatOutputs>);
  add("BM_TmsStep_TmsContactFused_FloatOutputs", &tms_step<B, FusedSchedule, Phase::step, 0, TmsLaw, TmsHeat, FloatOutputs>);
  // Heat on its own clock, as tms-fire integrates it (tms::HeatSubsteps<32>: one sub-step per step here, the
  // whole heat step taken in the pass that finds its limit).
  add("BM_TmsStep_TmsContactGather_HeatSubsteps",
      &tms_step<B, GatherSchedule, Phase::step, 0, TmsLaw, TmsHeat, tms::SoA<>, tms::HeatSubsteps<32>>);
  add("BM_RebuildCheck_VerletList", &tms_step<B, GatherSchedule, Phase::rebuild_check>);
  add("BM_PairPass_TmsContact", &tms_step<B, GatherSchedule, Phase::pair_pass>);
  add("BM_GatherPass_Leapfrog", &tms_step<B, GatherSchedule, Phase::gather_pass>);
  add("BM_FusedPass_TmsContact", &tms_step<B, FusedSchedule, Phase::fused_pass>);
  add("BM_SeriesRow_BackendReductions", &tms_step<B, FusedSchedule, Phase::series_row_backend>);
  add("BM_SeriesRow_HostDownload", &tms_step<B, FusedSchedule, Phase::series_row_download>);
#if defined(__CUDACC__)
  // Other launch shapes of the fused pass (threads per block x blocks per SM the registers are capped
  // for, lanes per particle) and a thinner Verlet skin, at the paper's size, beside tms::Cuda's own
  // shape (the unsuffixed names): benchmarks/RESULTS.md has the comparison.
  using tms::BasicFusedSchedule;
  using tms::LaunchShape;
  auto add_big = [](const char* name, auto fn) {
    benchmark::RegisterBenchmark(name, fn)->Args({1160000, 0})->UseManualTime()->Unit(benchmark::kMillisecond);
  };
  using F256x0 = BasicFusedSchedule<LaunchShape<256, 0>>;  // no register cap, one lane (before the tuning)
  using F256x2L1 = BasicFusedSchedule<LaunchShape<256, 2, 1>>;  // one lane (the default before 2026-12-13)
  using F256x2L4 = BasicFusedSchedule<LaunchShape<256, 2, 4>>;
  add_big("BM_FusedPass_TmsContact_256x0", &tms_step<B, F256x0, Phase::fused_pass>);
  add_big("BM_FusedPass_TmsContact_256x2L1", &tms_step<B, F256x2L1, Phase::fused_pass>);
  add_big("BM_FusedPass_TmsContact_256x2L4", &tms_step<B, F256x2L4, Phase::fused_pass>);
  add_big("BM_TmsStep_TmsContactFused_256x2L1", &tms_step<B, F256x2L1, Phase::step>);
  add_big("BM_TmsStep_TmsContactFused_256x0", &tms_step<B, F256x0, Phase::step>);
  add_big("BM_TmsStep_TmsContactFused_skin10", &tms_step<B, FusedSchedule, Phase::step, 10>);
  add_big("BM_FusedPass_TmsContact_skin10", &tms_step<B, FusedSchedule, Phase::fused_pass, 10>);
  // The breakdown: the same pass with parts of the physics taken out.
  using Fp = FusedSchedule;
  constexpr Phase fp = Phase::fused_pass;
  add_big("BM_FusedPass_NoForceNoHeat_parts", &tms_step<B, Fp, fp, 0, tms::NoForce, tms::NoHeat>);
  add_big("BM_FusedPass_TmsContactNoHeat_parts", &tms_step<B, Fp, fp, 0, TmsLaw, tms::NoHeat>);
  add_big("BM_FusedPass_HertzMindlinConduction_parts", &tms_step<B, Fp, fp, 0, tms::HertzMindlin, TmsHeat>);
#endif
  return true;
}();
}  // namespace tms_bench_sintering
#endif
