// A law of one's own timed on the shared 20k packed bed: one step, neighbour search included.
//   TMS_DATA_DIR=<folder with packed-bed-20k.txt> ./bench_own_law [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <tms/backend/openmp.hpp>
#include <tms/benchmark/packed_bed.hpp>
#include <tms/benchmark/timing.hpp>
#include <tms/tms.hpp>

// A linear spring-dashpot: force on j = (k delta - c v_n) n (tms/contact/hertz_mindlin.hpp explains
// the parts of a law).
struct LinearSpring {
  struct Params {
    double stiffness = 1e3;  // k [N/m]
    double damping = 0.0;    // c [N s/m]
  };
  struct State {};
  static TMS_HD State initial_state(const Params&, const tms::ContactGeometry&, bool) { return {}; }
  static TMS_HD tms::ContactForce eval(const Params& p, const tms::ContactGeometry& g, State&) {
    tms::ContactForce f;
    f.force = (p.stiffness * g.overlap - p.damping * tms::dot(g.contact_velocity, g.normal)) * g.normal;
    return f;
  }
};

static void BM_MechanicsStep_LinearSpring(benchmark::State& state) {
  tms::SimulationConfig config;
  config.time_step = 1e-3;     // [s]
  config.mass_scale = 1.8e19;  // the paper's mass scaling: the bed barely moves
  tms::Simulation<tms::OpenMP, LinearSpring> sim(tms::OpenMP{}, tms::bench::packed_bed(20000), {}, {}, config);
  tms::bench::time_steps(state, sim);  // 10 steps an iteration; counter particle_steps_per_s
}
BENCHMARK(BM_MechanicsStep_LinearSpring)->UseManualTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
