// What walls cost (tms/walls/): one step of the 100k packed bed (a cylinder, height = diameter) without
// walls and in a closed cylinder container of its own size (tms::CylinderWall round it, tms::Plane
// floor and lid: three walls, every particle tested against each every step, the outer layer touching
// them, stress-free at the start), with the backend's default schedule:
//   BM_WallsStep_HertzMindlin_NoWalls/N/threads, BM_WallsStep_HertzMindlin_Container/N/threads:
//     the Hertz-Mindlin step of BM_MechanicsStep_HertzMindlin (S_m = 1.8e19, dt = 1e-3 s);
//   BM_WallsStep_TmsContact_NoWalls/N/threads, BM_WallsStep_TmsContact_Container/N/threads:
//     the TMS step of BM_TmsStep_TmsContactGather (the TMS law, conduction with the alumina
//     correlations, the bed from T_min - 30 K to T_min + 30 K by height); the walls adiabatic;
//   BM_WallsStep_HertzMindlin_ContainerApart/N/threads: the container one radius clear of the bed, so
//     that every particle is tested against every wall and none touches (the test's cost alone).
// Counter particle_steps_per_s = N x steps / wall time, timed around a backend fence; wall_contacts:
// the particles touching a wall. threads: OpenMP threads (0 for the CUDA backend).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <type_traits>

#include "bench_tms_step.hpp"  // tms_bench_sintering::TmsLaw, TmsHeat, law_params
#include "tms/benchmark/packed_bed.hpp"
#include "tms/benchmark/timing.hpp"
#include "tms/core/simulation.hpp"
#include "tms/walls/walls.hpp"

namespace tms_bench_walls {

using tms_bench_sintering::TmsHeat;
using tms_bench_sintering::TmsLaw;

// Where the container's walls are: none, touching the outer layer, or one radius clear of it (every
// particle tested, none touching: the test's own cost).
enum class Container { none, touching, apart };

template <class B, class Law, Container container>
void walls_step(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  tms::ParticleSet bed = tms::bench::packed_bed(n);
  double radius = 0, z_lo = bed.position[0].z, z_hi = z_lo;
  for (std::size_t i = 0; i < bed.size(); ++i) {
    const tms::Vec3 x = bed.position[i];
    radius = std::max(radius, std::sqrt(x.x * x.x + x.y * x.y) + bed.radius[i]);
    z_lo = std::min(z_lo, x.z - bed.radius[i]), z_hi = std::max(z_hi, x.z + bed.radius[i]);
  }
  // The walls 0.5 % of a radius inside the outermost spheres: the bed's outer layer touches them (about
  // 6,400 spheres the cylinder, 1,500 each plane; stress-free at the start).
  const double inset = (container == Container::apart ? -1.0 : 0.005) * bed.radius[0];
  radius -= inset, z_lo += inset, z_hi -= inset;
  constexpr bool sinters = std::is_same_v<Law, TmsLaw>;
  using Heat = std::conditional_t<sinters, TmsHeat, tms::NoHeat>;
  typename Heat::Params heat;
  if constexpr (sinters) {
    const double T_min = TmsLaw::make().selector.minimum_temperature;
    bed.complete();
    for (std::size_t i = 0; i < bed.size(); ++i)
      bed.temperature[i] = T_min - 30.0 + 60.0 * (bed.position[i].z - z_lo) / (z_hi - z_lo);
    heat.template mechanism<tms::Conduction>().length_scaling = 1.21e-6;  // S_l of the paper's 22 um sample
  }
  tms::SimulationConfig config;
  config.time_step = 1e-3;
  config.mass_scale = 1.8e19;
  config.guard_interval = 0;
  const B backend = tms::bench::backend_with<B>(static_cast<int>(state.range(1)));
  const typename Law::Params law = tms_bench_sintering::law_params<Law>();
  if constexpr (container != Container::none) {
    using Sim = tms::Simulation<B, Law, Heat, tms::Walls<tms::Plane, tms::CylinderWall>>;
    typename Sim::wall_set_type walls;
    walls.add(tms::CylinderWall{{0, 0, 0}, {0, 0, 1}, radius});
    walls.add(tms::Plane{{0, 0, z_lo}, {0, 0, 1}});
    walls.add(tms::Plane{{0, 0, z_hi}, {0, 0, -1}});
    Sim sim(backend, bed, law, heat, config, walls);
    tms::bench::time_steps(state, sim, 1);
    std::size_t touching = 0;
    for (int w = 0; w < 3; ++w) touching += sim.walls().report(w).contacts;
    state.counters["wall_contacts"] = static_cast<double>(touching);
    state.counters["bytes_per_particle"] = static_cast<double>(sim.memory_bytes()) / static_cast<double>(n);
  } else {
    tms::Simulation<B, Law, Heat> sim(backend, bed, law, heat, config);
    tms::bench::time_steps(state, sim, 1);
    state.counters["bytes_per_particle"] = static_cast<double>(sim.memory_bytes()) / static_cast<double>(n);
  }
}

}  // namespace tms_bench_walls

#if defined(TMS_BENCH_BACKEND)
namespace tms_bench_walls {
inline const bool registered = [] {
  using B = TMS_BENCH_BACKEND;
  auto add = [](const char* name, auto fn) {
    benchmark::internal::Benchmark* b = benchmark::RegisterBenchmark(name, fn);
#if defined(__CUDACC__)
    b->Args({100000, 0});
#else
    b->Args({100000, 1})->Args({100000, 2});
#endif
    b->UseManualTime()->Unit(benchmark::kMillisecond);
  };
  add("BM_WallsStep_HertzMindlin_NoWalls", &walls_step<B, tms::HertzMindlin, Container::none>);
  add("BM_WallsStep_HertzMindlin_Container", &walls_step<B, tms::HertzMindlin, Container::touching>);
  add("BM_WallsStep_HertzMindlin_ContainerApart", &walls_step<B, tms::HertzMindlin, Container::apart>);
  add("BM_WallsStep_TmsContact_NoWalls", &walls_step<B, TmsLaw, Container::none>);
  add("BM_WallsStep_TmsContact_Container", &walls_step<B, TmsLaw, Container::touching>);
  return true;
}();
}  // namespace tms_bench_walls
#endif
