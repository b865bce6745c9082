// tms/benchmark/timing.hpp: Google Benchmark loops that time a tms::Simulation (or one of its kernels)
// by wall time around a fence of its backend, so that an asynchronous backend (CUDA) is timed to the
// end of its work, and report the counter particle_steps_per_s (particles x steps / wall time). Needs
// Google Benchmark: link tms::benchmark (find_package(tms COMPONENTS benchmark)). The benchmarks
// register with UseManualTime(). With tms/benchmark/packed_bed.hpp, a law of your own is timed on
// the shared beds in a few lines. A complete program (tests/install/bench_own_law.cpp is this
// program, built against the installed package and run by the test tms_install_consumer; the test
// tms_doc_snippet_timing_header keeps the two the same, the README shows it too):
//
//     // A law of one's own timed on the shared 20k packed bed: one step, neighbour search included.
//     //   TMS_DATA_DIR=<folder with packed-bed-20k.txt> ./bench_own_law [--benchmark_filter=...]
//     #include <benchmark/benchmark.h>
//
//     #include <tms/backend/openmp.hpp>
//     #include <tms/benchmark/packed_bed.hpp>
//     #include <tms/benchmark/timing.hpp>
//     #include <tms/tms.hpp>
//
//     // A linear spring-dashpot: force on j = (k delta - c v_n) n (tms/contact/hertz_mindlin.hpp explains
//     // the parts of a law).
//     struct LinearSpring {
//       struct Params {
//         double stiffness = 1e3;  // k [N/m]
//         double damping = 0.0;    // c [N s/m]
//       };
//       struct State {};
//       static TMS_HD State initial_state(const Params&, const tms::ContactGeometry&, bool) { return {}; }
//       static TMS_HD tms::ContactForce eval(const Params& p, const tms::ContactGeometry& g, State&) {
//         tms::ContactForce f;
//         f.force = (p.stiffness * g.overlap - p.damping * tms::dot(g.contact_velocity, g.normal)) * g.normal;
//         return f;
//       }
//     };
//
//     static void BM_MechanicsStep_LinearSpring(benchmark::State& state) {
//       tms::SimulationConfig config;
//       config.time_step = 1e-3;     // [s]
//       config.mass_scale = 1.8e19;  // the paper's mass scaling: the bed barely moves
//       tms::Simulation<tms::OpenMP, LinearSpring> sim(tms::OpenMP{}, tms::bench::packed_bed(20000), {}, {}, config);
//       tms::bench::time_steps(state, sim);  // 10 steps an iteration; counter particle_steps_per_s
//     }
//     BENCHMARK(BM_MechanicsStep_LinearSpring)->UseManualTime()->Unit(benchmark::kMillisecond);
//
//     BENCHMARK_MAIN();
//
// (end of example)
//
// The loops find fence(backend) by argument-dependent lookup: a backend of one's own provides it in
// its own namespace. The namespace is tms::bench, not tms::benchmark, so that Google Benchmark's
// ::benchmark stays unambiguous inside namespace tms.
#pragma once

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>

namespace tms::bench {

// A backend instance; `threads` sets the OpenMP thread count where the backend has one (0: OpenMP's
// default), and is ignored by a backend without threads (CUDA).
template <class B>
B backend_with(int threads) {
  B backend{};
  if constexpr (requires { backend.threads; }) backend.threads = threads;
  (void)threads;
  return backend;
}

// Sets the counter particle_steps_per_s: `particles` x `steps_per_iteration` x the iterations run, over
// the `seconds` they took in all.
inline void report_particle_steps(benchmark::State& state, std::size_t particles, std::size_t steps_per_iteration,
                                  double seconds) {
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps_per_iteration) * static_cast<double>(particles) *
                         static_cast<double>(state.iterations()) / seconds);
}

namespace detail {

// Calls `once` each iteration, then fences `backend`; each iteration's manual time is its wall time
// over `steps_per_call`. Returns the wall time of all iterations [s].
template <class Backend, class F>
double timed_loop(benchmark::State& state, const Backend& backend, F& once, std::size_t steps_per_call) {
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    once();
    fence(backend);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt / static_cast<double>(steps_per_call));
    seconds += dt;
  }
  return seconds;
}

}  // namespace detail

// Times `steps` steps of `sim` (Simulation::run) per iteration, after 3 warm-up steps (first kernels,
// contact regimes decided). The iteration time reported is the time of one step.
template <class Sim>
void time_steps(benchmark::State& state, Sim& sim, std::size_t steps = 10) {
  sim.run(3);
  fence(sim.backend());
  auto run = [&] { sim.run(steps); };
  const double seconds = detail::timed_loop(state, sim.backend(), run, steps);
  report_particle_steps(state, sim.size(), steps, seconds);
}

// Times one call of `once` (a kernel of `sim`, e.g. [&] { sim.pair_kernel(); }) per iteration, after
// one warm-up call; the counter takes one call as one step of every particle.
template <class Sim, class F>
void time_repeated(benchmark::State& state, Sim& sim, F&& once) {
  once();
  fence(sim.backend());
  const double seconds = detail::timed_loop(state, sim.backend(), once, 1);
  report_particle_steps(state, sim.size(), 1, seconds);
}

}  // namespace tms::bench
