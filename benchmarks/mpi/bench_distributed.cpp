// The distributed layer's step against the plain Simulation's, for strong scaling on the host:
//   mpiexec -n R build-mpi/bin/tms_bench_mpi [--benchmark_filter=...]     (OMP_NUM_THREADS=1 per rank)
//   BM_DistributedStep_TmsConduction/N/axis/balance: one step of tms::distributed::DistributedSimulation on
//     every rank of MPI_COMM_WORLD (migration when due, the local step, the ghost refresh, the one
//     reduction); balance 0: slabs of equal particle counts, 1: Balance::measured_cost (two
//     redistributions after 10 warm steps each, before the timed steps);
//   BM_Step_TmsConduction/N: the plain tms::Simulation on each rank alone (the one-rank baseline; run it
//     with -n 1).
// The TMS contact law with conduction (alumina), the shared packed bed across T_min (T_min - 30 K at the
// bottom to T_min + 30 K at the top: elastic and sintering contacts), dt = 1e-3 s, S_m = 1.8e19. Each
// iteration is 10 steps; its time is the slowest rank's, between barriers (manual time), and every rank
// runs the same fixed number of iterations (the loop is collective). Counters: particle_steps_per_s
// (N x steps / time), ghosts (summed over the ranks), ghost_bytes_per_step (summed), imbalance (the
// largest rank's compute time over the timed steps against the mean: 1 is balanced). Rank 0 reports.
#include <benchmark/benchmark.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/benchmark/packed_bed.hpp>
#include <tms/distributed/distributed_simulation.hpp>
#include <tms/tms.hpp>

#include "support/temperature_ramp.hpp"

namespace {

using Law = tms::TmsContact<>;
using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction>;
constexpr int steps_per_iteration = 10;

tms::ParticleSet bed_across_t_min(std::size_t n) {
  tms::ParticleSet bed = tms::bench::packed_bed(n);
  const double T_min = Law::make().selector.minimum_temperature;
  tms_bench::ramp_temperature(bed, T_min - 30.0, T_min + 30.0);
  return bed;
}
Heat::Params heat() {
  Heat::Params h;
  h.mechanism<tms::Conduction>().length_scaling = 1.21e-6;  // S_l of the paper's 22 um sample
  return h;
}
tms::SimulationConfig config() {
  tms::SimulationConfig c;
  c.time_step = 1e-3;
  c.mass_scale = 1.8e19;
  return c;
}

// Times `steps` on every rank; the iteration's time is the slowest rank's.
template <class Run>
void time_collective(benchmark::State& state, std::size_t n, Run&& run) {
  for (auto _ : state) {
    MPI_Barrier(MPI_COMM_WORLD);
    const double start = MPI_Wtime();
    run();
    double mine = MPI_Wtime() - start, slowest = 0;
    MPI_Allreduce(&mine, &slowest, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    state.SetIterationTime(slowest);
  }
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(n * steps_per_iteration), benchmark::Counter::kIsIterationInvariantRate);
}

// state.range(1): the slabs' axis (-1: the longest, z, along the temperature ramp, so the ranks at the top
// hold the sintering contacts; 0: x, across it, so every slab holds both regimes); state.range(2): the
// balance (0: particle count, 1: measured cost).
void BM_DistributedStep_TmsConduction(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const tms::distributed::Communicator world;
  tms::distributed::DistributedOptions options;
  options.axis = static_cast<int>(state.range(1));
  const bool measured = state.range(2) == 1;
  if (measured) options.balance = tms::distributed::Balance::measured_cost;
  tms::distributed::DistributedSimulation<tms::OpenMP, Law, Heat> sim(world, tms::OpenMP{}, bed_across_t_min(n),
                                                                      Law::make(), heat(), config(), options);
  sim.run(3);  // warm
  for (int round = 0; measured && round < 2; ++round) {
    sim.run(steps_per_iteration);
    sim.redistribute();
  }
  sim.run(1);  // the list built again after the redistribution, outside the timed steps
  const double before = sim.stats().compute_since;
  time_collective(state, n, [&] { sim.run(steps_per_iteration); });
  const double mine = sim.stats().compute_since - before;
  const long long us = std::llround(mine * 1e6), all = world.sum(us);
  const double slowest = world.max(mine);
  state.counters["ranks"] = world.size();
  state.counters["imbalance"] = all > 0 ? slowest * 1e6 * world.size() / static_cast<double>(all) : 1.0;
  state.counters["ghosts"] = static_cast<double>(world.sum(static_cast<long long>(sim.stats().ghosts)));
  state.counters["ghost_bytes_per_step"] =
      static_cast<double>(world.sum(static_cast<long long>(sim.stats().ghost_bytes_per_step)));
}
BENCHMARK(BM_DistributedStep_TmsConduction)
    ->Args({100000, -1, 0})
    ->Args({100000, 0, 0})
    ->Args({100000, -1, 1})
    ->Args({100000, 0, 1})
    ->Iterations(5)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

void BM_Step_TmsConduction(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  tms::Simulation<tms::OpenMP, Law, Heat> sim(tms::OpenMP{}, bed_across_t_min(n), Law::make(), heat(), config());
  sim.run(3);
  time_collective(state, n, [&] { sim.run(steps_per_iteration); });
}
BENCHMARK(BM_Step_TmsConduction)->Arg(100000)->Iterations(5)->UseManualTime()->Unit(benchmark::kMillisecond);

// Ranks other than 0 run the same loops and report nothing.
struct Silent : benchmark::BenchmarkReporter {
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>&) override {}
};

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  benchmark::Initialize(&argc, argv);
  if (rank == 0) {
    benchmark::RunSpecifiedBenchmarks();
  } else {
    Silent silent;
    benchmark::RunSpecifiedBenchmarks(&silent);
  }
  benchmark::Shutdown();
  MPI_Finalize();
}
