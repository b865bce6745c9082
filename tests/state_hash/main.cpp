// tms-state-hash: hashes the whole state of short runs, so that a change to the step can be shown to
// keep the results bit for bit (scripts/state-hash builds this same file against two commits' headers
// and compares the lines). Uses only the library API that every version since 0.1 has.
//
// Cases (each on the backend of this build, with both step schedules):
//   firing20k: the shared 20k packed bed (../shared/data) with the TMS law, conduction, radiation and
//     convection, the alumina correlations, S_m = 1.8e19, dt = 1 ms, the temperature rising with height
//     from T_min - 30 K to T_min + 30 K and the outer layer flagged (every regime, every heat mechanism),
//     hashed after 300 and 1500 steps;
//   cloud: 400 Hertz-Mindlin spheres falling under gravity with a small skin (tangential springs, many
//     neighbour rebuilds), after 800 steps.
// Hashed: every particle's position, velocity, spin and temperature, and every listed pair's (i, j,
// active, state) in list order (each state member by value, never padding).
// Usage: tms-state-hash [data folder]   (default: TMS_DATA_DIR or ../shared/data)
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#if defined(TMS_STATE_HASH_CUDA)
#include <tms/backend/cuda.hpp>
#endif
#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>
#include <tms/thermal/conduction.hpp>
#include <tms/thermal/convection.hpp>
#include <tms/thermal/properties.hpp>
#include <tms/thermal/radiation.hpp>
#include <tms/sample/outer_layer.hpp>

// By path, not <tms/...>: the base commits built by scripts/state-hash predate tms/benchmark/.
#define TMS_SHARED_DATA_DIR "../shared/data"  // the default folder when TMS_DATA_DIR is not set
#include "../../include/tms/benchmark/packed_bed.hpp"

namespace {

#if defined(TMS_STATE_HASH_CUDA)
using Backend = tms::Cuda;
#else
using Backend = tms::OpenMP;
#endif

struct Hash {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bit
  void bytes(const void* p, std::size_t n) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void add(double v) { bytes(&v, sizeof v); }
  void add(std::int64_t v) { bytes(&v, sizeof v); }
  void add(const tms::Vec3& v) { add(v.x), add(v.y), add(v.z); }
};

void hash_state(Hash& h, const tms::HertzMindlin::State& s) {
  h.add(s.plastic_overlap);
  h.add(s.tangential_spring);
}
void hash_state(Hash& h, const tms::TmsContact<>::State& s) {
  hash_state(h, s.elastic);
  h.add(static_cast<std::int64_t>(s.regime));
}

template <class Sim>
std::uint64_t state_hash(const Sim& sim) {
  Hash h;
  const tms::ParticleSet p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    h.add(p.position[i]);
    h.add(p.velocity[i]);
    h.add(p.angular_velocity[i]);
    h.add(p.temperature[i]);
  }
  for (const auto& c : sim.contacts()) {
    h.add(static_cast<std::int64_t>(c.i));
    h.add(static_cast<std::int64_t>(c.j));
    h.add(static_cast<std::int64_t>(c.active ? 1 : 0));
    if (c.active) hash_state(h, c.state);
  }
  return h.h;
}

using Law = tms::TmsContact<>;
using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction, tms::Radiation, tms::Convection>;

template <class Schedule>
void firing20k(const std::string& data, const char* schedule_name) {
  tms::ParticleSet bed = tms::bench::load_packed_bed(data + "/packed-bed-20k.txt");
  const Law::Params law = Law::make();
  const double T_min = law.selector.minimum_temperature;
  double z_lo = bed.position[0].z, z_hi = z_lo;
  for (const tms::Vec3& x : bed.position) z_lo = std::fmin(z_lo, x.z), z_hi = std::fmax(z_hi, x.z);
  bed.complete();
  for (std::size_t i = 0; i < bed.size(); ++i)
    bed.temperature[i] = T_min - 30.0 + 60.0 * (bed.position[i].z - z_lo) / (z_hi - z_lo);
  const tms::Cylinder c = tms::bounding_cylinder(bed);
  tms::mark_surface_shell(bed, c);
  Heat::Params heat;
  heat.mechanism<tms::Conduction>().length_scaling = 1.21e-6;  // S_l, S_a of the paper's 22 um sample
  heat.mechanism<tms::Radiation>().area_scaling = 1.1e-3;
  heat.mechanism<tms::Convection>().area_scaling = 1.1e-3;
  tms::SimulationConfig config;
  config.time_step = 1e-3;
  config.mass_scale = 1.8e19;
  config.environment_temperature = T_min + 100.0;
  tms::Simulation<Backend, Law, Heat, tms::Leapfrog, tms::VerletSearch, Schedule> sim(Backend{}, bed, law, heat, config);
  sim.run(300);
  std::printf("%s firing20k %s steps=300 %016llx\n", Backend::name, schedule_name,
              static_cast<unsigned long long>(state_hash(sim)));
  sim.run(1200);
  std::printf("%s firing20k %s steps=1500 %016llx builds=%zu\n", Backend::name, schedule_name,
              static_cast<unsigned long long>(state_hash(sim)), sim.neighbor_builds());
}

template <class Schedule>
void cloud(const char* schedule_name) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  tms::ParticleSet ps;
  const double R = 1e-4;
  for (int k = 0; k < 400; ++k) {
    const tms::Vec3 x{6 * R * (k % 8) + 0.3 * R * u(rng), 6 * R * ((k / 8) % 8) + 0.3 * R * u(rng), 2.2 * R * (k / 64) + 0.1 * R * u(rng)};
    ps.add(x, R * (1.0 + 0.1 * u(rng)), {0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)}, {10 * u(rng), 10 * u(rng), 10 * u(rng)});
  }
  const auto law = tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.5);
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 2e-7;
  cfg.gravity = {0, 0, -9.81e4};
  cfg.skin = 0.05e-4;
  tms::Simulation<Backend, tms::HertzMindlin, tms::NoHeat, tms::Leapfrog, tms::VerletSearch, Schedule> sim(Backend{}, ps, law, {}, cfg);
  sim.run(800);
  std::printf("%s cloud %s steps=800 %016llx builds=%zu\n", Backend::name, schedule_name,
              static_cast<unsigned long long>(state_hash(sim)), sim.neighbor_builds());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : tms::bench::data_dir();
  try {
    cloud<tms::GatherSchedule>("gather");
    cloud<tms::FusedSchedule>("fused");
    firing20k<tms::GatherSchedule>(data, "gather");
    firing20k<tms::FusedSchedule>(data, "fused");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tms-state-hash: %s\n", e.what());
    return 1;
  }
  return 0;
}
