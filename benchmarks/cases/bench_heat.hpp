// Heat benchmarks on the shared packed beds, the heat-only path (tms::NoForce + tms::Frozen):
//   BM_HeatStep_Conduction/N/threads      one step, conduction through every contact (eqs. 6-8)
//   BM_HeatStep_AllMechanisms/N/threads   one step, conduction + radiation + convection on the paper's
//                                         outer layer (eqs. 3-8), furnace at 1350 °C
// Alumina properties (eqs. 1, 2), the paper's S_a and S_l. Counter particle_steps_per_s =
// N x steps / wall time, timed around a backend fence. threads: OpenMP threads (0 on CUDA).
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <type_traits>

#include "tms/benchmark/packed_bed.hpp"
#include "tms/benchmark/timing.hpp"
#include "tms/contact/no_force.hpp"
#include "tms/core/integrator.hpp"
#include "tms/core/simulation.hpp"
#include "tms/sample/outer_layer.hpp"
#include "tms/thermal/conduction.hpp"
#include "tms/thermal/convection.hpp"
#include "tms/thermal/heat_model.hpp"
#include "tms/thermal/properties.hpp"
#include "tms/thermal/radiation.hpp"
#include "tms/thermal/similarity.hpp"

namespace tms_bench_heat {

using tms::bench::backend_with;

template <class B, class... M>
void heat_step(benchmark::State& state) {
  using Heat = tms::Heat<tms::AluminaProperties, M...>;
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const B backend = backend_with<B>(static_cast<int>(state.range(1)));
  tms::ParticleSet p =
      tms::bench::packed_bed(n);
  // the paper's outer layer: R0 = R / 1.015, the radius before scaling (MODEL.md 6)
  tms::mark_outer_layer(p, tms::bounding_cylinder(p), p.radius[0] / 1.015);
  const auto S = tms::ThermalSimilarity::from_diameters(22e-6, 20e-3);  // the paper's 1.1e-3, 1.21e-6
  typename Heat::Params h;
  if constexpr (((std::is_same_v<M, tms::Conduction>) || ...))
    h.template mechanism<tms::Conduction>().length_scaling = S.length_scaling;
  if constexpr (((std::is_same_v<M, tms::Radiation>) || ...))
    h.template mechanism<tms::Radiation>().area_scaling = S.area_scaling;
  if constexpr (((std::is_same_v<M, tms::Convection>) || ...))
    h.template mechanism<tms::Convection>().area_scaling = S.area_scaling;
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;
  cfg.guard_interval = 0;
  cfg.environment_temperature = 1623.15;
  tms::Simulation<B, tms::NoForce, Heat, tms::Frozen> sim(backend, p, {}, h, cfg);
  tms::bench::time_steps(state, sim);
  state.counters["pairs"] = static_cast<double>(sim.neighbor_list().pair_count());
}

}  // namespace tms_bench_heat

#if defined(TMS_BENCH_BACKEND)
namespace tms_bench_heat {
inline const bool registered = [] {
  benchmark::RegisterBenchmark("BM_HeatStep_Conduction", heat_step<TMS_BENCH_BACKEND, tms::Conduction>)
      ->ArgsProduct({{20000, 100000}, {1, 2}})
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_HeatStep_AllMechanisms",
                               heat_step<TMS_BENCH_BACKEND, tms::Conduction, tms::Radiation, tms::Convection>)
      ->ArgsProduct({{20000, 100000}, {1, 2}})
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond);
  return true;
}();
}  // namespace tms_bench_heat
#endif
