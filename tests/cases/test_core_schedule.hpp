// The two step schedules (tms/core/schedule.hpp) against each other on every backend: GatherSchedule
// evaluates each pair once and gathers stored results; FusedSchedule evaluates each pair from both
// sides in one pass over particles. Same physics, same summation order: bit-identical where one
// compiler builds both (the host), within 1e-12 on the GPU (nvcc contracts the two kernels' arithmetic
// into FMAs independently). Also: the fused pass gives exactly opposite pair forces (Newton's third law
// to the last bit on the host), and a fused run is bit-identical when repeated, also with several lanes
// per particle, and whatever the skin.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>

#include "cases/test_core_mechanics.hpp"  // tms_test::random_cloud
#include "support/green_body.hpp"
#include "tms/sample/outer_layer.hpp"
#include "tms/sample/packing.hpp"
#include "tms/thermal/conduction.hpp"
#include "tms/thermal/convection.hpp"
#include "tms/thermal/properties.hpp"
#include "tms/thermal/radiation.hpp"

namespace tms_test_schedule {

#if defined(__CUDACC__)
constexpr double tolerance = 1e-12;  // relative; the two kernels may contract FMAs differently
#else
constexpr double tolerance = 0.0;    // bit for bit
#endif

// Largest relative difference between two runs' particles (positions, velocities, spins, temperatures).
inline double difference(const tms::ParticleSet& a, const tms::ParticleSet& b) {
  double worst = 0;
  auto rel = [&](const tms::Vec3& x, const tms::Vec3& y) {
    worst = std::max(worst, tms::norm(x - y) / (tms::norm(y) + 1e-300));
  };
  for (std::size_t i = 0; i < a.size(); ++i) {
    rel(a.position[i], b.position[i]);
    rel(a.velocity[i], b.velocity[i]);
    rel(a.angular_velocity[i], b.angular_velocity[i]);
    worst = std::max(worst, std::abs(a.temperature[i] - b.temperature[i]) / b.temperature[i]);
  }
  return worst;
}

using tms_test::green_body_across_t_min;  // tests/support/green_body.hpp

}  // namespace tms_test_schedule

TEST_CASE_TEMPLATE("Schedule: gather and fused steps agree (Hertz-Mindlin cloud with gravity and rebuilds)", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_schedule;
  const auto ps = tms_test::random_cloud(400, 1e-4, 31, 0.3);
  const auto law = tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.5);
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 2e-7;
  cfg.gravity = {0, 0, -9.81e4};
  cfg.skin = 0.05e-4;  // small skin: many rebuilds, state carried across each
  using Law = tms::HertzMindlin;
  tms::Simulation<B, Law, tms::NoHeat, tms::Leapfrog, tms::VerletSearch, tms::GatherSchedule> gather(B{}, ps, law, {}, cfg);
  tms::Simulation<B, Law, tms::NoHeat, tms::Leapfrog, tms::VerletSearch, tms::FusedSchedule> fused(B{}, ps, law, {}, cfg);
  gather.run(800);
  fused.run(800);
  CHECK(fused.neighbor_builds() > 3);
  CHECK(fused.neighbor_builds() == gather.neighbor_builds());
  const double worst = difference(fused.particles(), gather.particles());
  MESSAGE("backend " << std::string(B::name) << ": fused vs gather, largest relative difference " << worst);
  CHECK(worst <= tolerance);
  // Contact states (tangential springs) carried the same way.
  const auto cg = gather.contacts(), cf = fused.contacts();
  REQUIRE(cg.size() == cf.size());
  double spring = 0;
  for (std::size_t k = 0; k < cg.size(); ++k) {
    CHECK(cg[k].active == cf[k].active);
    spring = std::max(spring, tms::norm(cg[k].state.tangential_spring - cf[k].state.tangential_spring) /
                                  (tms::norm(cg[k].state.tangential_spring) + 1e-30));
  }
  CHECK(spring <= (tolerance > 0 ? 1e-9 : 0.0));
}

TEST_CASE_TEMPLATE("Schedule: gather and fused steps agree on a TMS firing across T_min with all heat mechanisms", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_schedule;
  using Law = tms::TmsContact<>;
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction, tms::Radiation, tms::Convection>;
  const Law::Params law = Law::make();
  const tms::ParticleSet ps = green_body_across_t_min<B>(law.selector.minimum_temperature);
  const Heat::Params heat = tms_test::paper_sample_heat<Heat>();
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;
  cfg.mass_scale = 1.8e19;
  cfg.environment_temperature = law.selector.minimum_temperature;  // the regime boundary stays inside
  using Gather = tms::Simulation<B, Law, Heat, tms::Leapfrog, tms::VerletSearch, tms::GatherSchedule>;
  using Fused = tms::Simulation<B, Law, Heat, tms::Leapfrog, tms::VerletSearch, tms::FusedSchedule>;
  Gather gather(B{}, ps, law, heat, cfg);
  Fused fused(B{}, ps, law, heat, cfg);
  gather.run(600);
  fused.run(600);
  const tms::RegimeCounts regimes = tms::count_regimes(fused.contacts());
  MESSAGE("regimes after 600 steps: " << regimes.elastic << " elastic, " << regimes.sintering << " sintering, " << regimes.sintering_repulsion << " with repulsion");
  CHECK(regimes.elastic > 100);  // both regimes are exercised
  CHECK(regimes.sintering + regimes.sintering_repulsion > 100);
  // Memory: at least the particle fields (13 per particle, 104 B of them doubles or Vec3) and the
  // contact states; the fused schedule stores no pair results, so it holds less than the gather one.
  const std::size_t n = ps.size(), np = fused.neighbor_list().pair_count();
  CHECK(fused.memory_bytes() > n * 150 + np * sizeof(typename Fused::state_type));
  CHECK(fused.memory_bytes() < gather.memory_bytes());
  const double worst = difference(fused.particles(), gather.particles());
  MESSAGE("backend " << std::string(B::name) << ": TMS firing, fused vs gather, largest relative difference " << worst);
  CHECK(worst <= tolerance);
  // The last step's heat flow per particle (conduction summed over pairs plus surface heat).
  const auto a = tms::to_host(fused.backend(), fused.arrays().heat_flow);
  const auto b = tms::to_host(gather.backend(), gather.arrays().heat_flow);
  double q = 0;
  for (std::size_t i = 0; i < a.size(); ++i) q = std::max(q, std::abs(a[i] - b[i]) / (std::abs(b[i]) + 1e-30));
  CHECK(q <= (tolerance > 0 ? 1e-9 : 0.0));
}

TEST_CASE_TEMPLATE("Schedule: the fused pass with 4 lanes per particle agrees with gather and repeats bit for bit", B,
                   TMS_TEST_BACKENDS) {
  // On CUDA, 4 threads share each particle: they evaluate 4 pairs at once and each adds all 4 actions
  // in list order, so the sums keep the gather's order (within the FMA tolerance of two kernels), and
  // repeats are bit-identical. On the host (one lane), the gather's code exactly.
  using namespace tms_test_schedule;
  using Law = tms::TmsContact<>;
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction, tms::Radiation>;
  using Lanes4 = tms::BasicFusedSchedule<tms::LaunchShape<64, 0, 4>>;
  const Law::Params law = Law::make();
  const tms::ParticleSet ps = green_body_across_t_min<B>(law.selector.minimum_temperature);
  Heat::Params heat;
  heat.mechanism<tms::Conduction>().length_scaling = 1.21e-6;
  heat.mechanism<tms::Radiation>().area_scaling = 1.1e-3;
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;
  cfg.mass_scale = 1.8e19;
  cfg.environment_temperature = law.selector.minimum_temperature;
  tms::Simulation<B, Law, Heat, tms::Leapfrog, tms::VerletSearch, tms::GatherSchedule> gather(B{}, ps, law, heat, cfg);
  tms::Simulation<B, Law, Heat, tms::Leapfrog, tms::VerletSearch, Lanes4> lanes(B{}, ps, law, heat, cfg);
  tms::Simulation<B, Law, Heat, tms::Leapfrog, tms::VerletSearch, Lanes4> again(B{}, ps, law, heat, cfg);
  gather.run(300);
  lanes.run(300);
  again.run(300);
  const double worst = difference(lanes.particles(), gather.particles());
  MESSAGE("backend " << std::string(B::name) << ": 4-lane fused vs gather, largest relative difference " << worst);
  CHECK(worst <= tolerance);
  CHECK(difference(lanes.particles(), again.particles()) == 0.0);
  const auto a = tms::to_host(lanes.backend(), lanes.arrays().heat_flow);
  const auto b = tms::to_host(gather.backend(), gather.arrays().heat_flow);
  double q = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) q = std::max(q, std::abs(a[i] - b[i])), scale = std::max(scale, std::abs(b[i]));
  CHECK(scale > 0);
  CHECK(q <= (tolerance > 0 ? 1e-9 * scale : 0.0));
  // The same pass with one lane per particle: the same sums in the same order, so the same bits (what
  // lets a run resume with another TMS_CUDA_FUSED_LANES).
  tms::Simulation<B, Law, Heat, tms::Leapfrog, tms::VerletSearch, tms::BasicFusedSchedule<tms::LaunchShape<64, 0, 1>>> one(
      B{}, ps, law, heat, cfg);
  one.run(300);
  CHECK(difference(lanes.particles(), one.particles()) == 0.0);
  // A thinner skin lists fewer non-touching pairs, so other pairs share a lane group: same trajectory.
  cfg.skin = 0.05 * 1e-7;
  tms::Simulation<B, Law, Heat, tms::Leapfrog, tms::VerletSearch, Lanes4> thin(B{}, ps, law, heat, cfg);
  thin.run(300);
  CHECK(thin.neighbor_list().pair_count() < lanes.neighbor_list().pair_count());
  CHECK(difference(thin.particles(), lanes.particles()) == 0.0);
}

TEST_CASE_TEMPLATE("Schedule: the fused pass gives exactly opposite pair forces", B, TMS_TEST_BACKENDS) {
  // Two particles only, no gravity: each evaluates the one pair from its side; the forces must cancel.
  const double R = 1e-4;
  tms::ParticleSet ps;
  ps.add({0, 0, 0}, R, {0.3, -0.1, 0.2}, {100, -50, 20});
  ps.add({1.905 * R, 0.05 * R, -0.03 * R}, 0.9 * R, {-0.2, 0.4, 0.1}, {-30, 70, 10});
  const auto law = tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.5);
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 1e-7;
  tms::Simulation<B, tms::HertzMindlin, tms::NoHeat, tms::Leapfrog, tms::VerletSearch, tms::FusedSchedule> sim(
      B{}, ps, law, {}, cfg);
  int touching = 0;  // they start 0.006 R apart, closing at 0.5 m/s: in contact after about 12 steps
  for (int s = 0; s < 60; ++s) {
    sim.step();
    const auto f = tms::to_host(sim.backend(), sim.arrays().force);
    if (tms::norm(f[0]) > 0) ++touching;
    CHECK(f[0].x == -f[1].x);
    CHECK(f[0].y == -f[1].y);
    CHECK(f[0].z == -f[1].z);
  }
  CHECK(touching > 10);
}

TEST_CASE("Schedule: the open-pair prefilter skips only pairs that cannot touch, and changes no bit of the others") {
  // StepPhysics::evaluate_pair's pair_overlap<SkipOpen = true> leaves out the square root and the division where
  // |d|^2 > (R_i + R_j)^2 (1 + 1e-12). Pairs placed a few ulps either side of touching, and either side
  // of the skip threshold, with random radii and directions: every pair the full computation finds
  // touching must come out with the same bits, and the skip must act beyond its threshold.
  using Sim = tms::Simulation<tms::OpenMP, tms::HertzMindlin, tms::NoHeat, tms::Leapfrog, tms::VerletSearch,
                              tms::FusedSchedule>;
  const double R = 1e-7;
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0), radius(0.5 * R, 1.5 * R);
  tms::ParticleSet ps;
  std::vector<double> gap;  // the pair's intended relative gap dist / (R_i + R_j) - 1
  for (int m = -40; m <= 40; ++m)
    for (double base : {0.0, 5e-13, 2e-12}) {  // at contact, at the threshold (d^2: 1e-12), beyond it
      for (int rep = 0; rep < 8; ++rep) {
        const double ri = radius(rng), rj = radius(rng);
        tms::Vec3 n{u(rng), u(rng), u(rng)};
        n = (1.0 / tms::norm(n)) * n;
        const std::size_t c = ps.size() / 2;  // the pairs on a grid 6 R apart, near the origin so that the
        const tms::Vec3 a{6.0 * R * double(c % 16), 6.0 * R * double(c / 16 % 16), 6.0 * R * double(c / 256)};
        // positions' rounding (~1e-15 of the distance) stays far below the skip margin
        const double g = base + m * 0x1p-52;
        ps.add(a, ri);
        ps.add(a + (ri + rj) * (1.0 + g) * n, rj);
        gap.push_back(g);
      }
    }
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 1e-9;
  Sim sim(tms::OpenMP{}, ps, tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.5), {}, cfg);
  const auto v = sim.arrays().view();
  int touching = 0, open_full = 0, skipped = 0, skipped_far = 0, far = 0;
  for (std::size_t k = 0; k < gap.size(); ++k) {
    const int i = static_cast<int>(2 * k), j = i + 1;
    tms::ContactGeometry full, fast;
    Sim::physics_type::pair_overlap(v, i, j, full);
    Sim::physics_type::pair_overlap</*SkipOpen=*/true>(v, i, j, fast);
    if (full.overlap > 0) {
      ++touching;
      CHECK(fast.overlap == full.overlap);
      CHECK(fast.distance == full.distance);
      CHECK(fast.normal.x == full.normal.x);
      CHECK(fast.normal.y == full.normal.y);
      CHECK(fast.normal.z == full.normal.z);
    } else {
      ++open_full;
      CHECK_FALSE(fast.overlap > 0);
    }
    if (fast.overlap == -HUGE_VAL) ++skipped;
    if (gap[k] > 1.1e-12) {  // beyond the threshold by far more than the positions' rounding
      ++far;
      if (fast.overlap == -HUGE_VAL) ++skipped_far;
    }
  }
  MESSAGE("prefilter: " << touching << " touching, " << open_full << " open, " << skipped << " skipped");
  CHECK(touching > 100);      // the pairs at contact straddle it
  CHECK(open_full > touching);
  CHECK(skipped > 0);
  CHECK(far > 0);
  CHECK(skipped_far == far);  // the skip acts beyond its threshold
  CHECK(skipped < open_full); // and not on every open pair: those just apart take the full path
}

TEST_CASE("Schedule: the pair pass's two-lane overlaps give pair_overlap's bits") {
  // StepPhysics::pair_overlaps, the first stage of the host's pair pass, evaluates two pairs at a time in the
  // lanes of one SSE2 register (tms/core/detail/two_lanes.hpp). Every pair of a cloud of random radii, in
  // contact, apart, far apart and at coincident centres (the normal's fallback), in an odd count (the
  // scalar tail), in either lane: each field must have pair_overlap's bits.
  using Sim = tms::Simulation<tms::OpenMP, tms::HertzMindlin, tms::NoHeat>;
  const double R = 1e-7;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0), radius(0.5 * R, 1.5 * R);
  tms::ParticleSet ps;
  for (int k = 0; k < 40; ++k) ps.add({4 * R * u(rng), 4 * R * u(rng), 4 * R * u(rng)}, radius(rng));
  ps.add(ps.position[7], radius(rng));  // centres that coincide with particles 7 and 8
  ps.add(ps.position[8], ps.radius[8]);
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 1e-9;
  std::vector<int> first, second;
  for (int i = 0; i < static_cast<int>(ps.size()); ++i)
    for (int j = 0; j < static_cast<int>(ps.size()); ++j)
      if (i != j && (i + 3 * j) % 5 != 0) first.push_back(i), second.push_back(j);
  first.push_back(7), second.push_back(40), first.push_back(40), second.push_back(7), first.push_back(8), second.push_back(41);
  if (first.size() % 2 == 0) first.push_back(0), second.push_back(1);
  REQUIRE(first.size() % 2 == 1);
  Sim sim(tms::OpenMP{}, ps, tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.5), {}, cfg);
  const auto v = sim.arrays().view();
  using Physics = Sim::physics_type;
  const std::size_t n = first.size();
  std::vector<Physics::PairOverlap> block(n);
  Physics::pair_overlaps(v, first.data(), second.data(), 0, n, block.data());
  auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  std::size_t mismatches = 0, touching = 0, coincident = 0;
  for (std::size_t k = 0; k < n; ++k) {
    tms::ContactGeometry g;
    Physics::pair_overlap(v, first[k], second[k], g);
    const Physics::PairOverlap& b = block[k];
    const bool same = same_bits(b.normal.x, g.normal.x) && same_bits(b.normal.y, g.normal.y) &&
                      same_bits(b.normal.z, g.normal.z) && same_bits(b.distance, g.distance) &&
                      same_bits(b.radius_i, g.radius_i) && same_bits(b.radius_j, g.radius_j) &&
                      same_bits(b.overlap, g.overlap);
    mismatches += same ? 0 : 1;
    touching += g.overlap > 0 ? 1 : 0;
    coincident += g.distance == 0 ? 1 : 0;
  }
  CHECK(mismatches == 0);
  CHECK(coincident >= 3);
  CHECK(touching > 20);
  CHECK(touching < n / 2);
#if defined(__x86_64__)
  CHECK(TMS_TWO_LANES == 1);  // the lanes were what this compared
#endif
}

TEST_CASE("Schedule: the gather's two-lane sums give the scalar sums' bits") {
  // The host gather adds each particle's pair actions into StepPhysics::PackedSums (x and y in the lanes of
  // one register). Random actions, dashpot tensors and velocities of both signs over many decades, added
  // from either side in a random order to both forms: every component must come out with the same bits.
  using Physics = tms::StepPhysics<tms::TmsContact<>, tms::Heat<tms::AluminaProperties, tms::Conduction>>;
  static_assert(Physics::implicit && Physics::heat_in_pass);
#if TMS_TWO_LANES
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), decade(-12.0, 3.0);
  auto x = [&] { return u(rng) * std::pow(10.0, decade(rng)); };
  auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  auto same = [&](const tms::Vec3& a, const tms::Vec3& b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); };
  std::vector<tms::Vec3> velocity(16);
  for (tms::Vec3& v : velocity) v = {x(), x(), x()};
  int mismatches = 0;
  for (int particle = 0; particle < 200; ++particle) {
    Physics::ParticleSums scalar;
    scalar.force = {x(), x(), x()};
    Physics::PackedSums lanes = Physics::pack(scalar);
    const double R = std::fabs(x());
    for (int pair = 0; pair < 12; ++pair) {
      Physics::PairActionExplicit a;
      a.force = {x(), x(), x()};
      a.torque_direction = {x(), x(), x()};
      a.half_overlap = 1e-3 * R * u(rng);
      a.heat = x();
      const tms::Sym3 d{x(), x(), x(), x(), x(), x()};
      const bool first = u(rng) > 0, damped = u(rng) > 0;
      const int other = static_cast<int>(rng() % velocity.size());
      Physics::add_pair_common(scalar, first, R, a);
      Physics::add_pair_common(lanes, first, R, a);
      if (damped) {
        Physics::add_dashpot(scalar, d, velocity.data(), other);
        Physics::add_dashpot(lanes, d, velocity.data(), other);
      }
    }
    const Physics::ParticleSums back = Physics::unpack(lanes);
    const tms::Sym3 &p = back.damping, &q = scalar.damping;
    const bool all = same(back.force, scalar.force) && same(back.torque, scalar.torque) &&
                     same(back.damping_rhs, scalar.damping_rhs) && same_bits(back.heat, scalar.heat) &&
                     same_bits(p.xx, q.xx) && same_bits(p.yy, q.yy) && same_bits(p.zz, q.zz) && same_bits(p.xy, q.xy) &&
                     same_bits(p.xz, q.xz) && same_bits(p.yz, q.yz);
    mismatches += all ? 0 : 1;
  }
  CHECK(mismatches == 0);
#elif defined(__x86_64__)
  FAIL("TMS_TWO_LANES should be 1 on x86-64 host code");
#endif
}

TEST_CASE("Schedule: each backend names its default schedule") {
  static_assert(std::same_as<tms::default_schedule_t<tms::OpenMP>, tms::GatherSchedule>);
  static_assert(tms::StepSchedule<tms::FusedSchedule> && tms::StepSchedule<tms::GatherSchedule>);
  static_assert(!tms::StepSchedule<int>);
  using HostSim = tms::Simulation<tms::OpenMP, tms::HertzMindlin>;
  CHECK(std::string(HostSim::schedule_type::name) == "gather");
}
