// Hertz-Mindlin mechanics on every backend: closed-form Hertz impact, restitution, conservation of
// momentum, the stress-free green body, determinism, and backend agreement.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"
#include "support/clouds.hpp"  // tms_test::Rng, random_cloud, lattice_cloud

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <type_traits>
#include <utility>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>

namespace tms_test {

// Two equal spheres approaching head-on along x at relative speed v0.
inline tms::ParticleSet head_on_pair(double R, double v0, double gap) {
  tms::ParticleSet ps;
  ps.add({-R - 0.5 * gap, 0, 0}, R, {0.5 * v0, 0, 0});
  ps.add({R + 0.5 * gap, 0, 0}, R, {-0.5 * v0, 0, 0});
  return ps;
}

inline bool bitwise_equal(const std::vector<tms::Vec3>& a, const std::vector<tms::Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(tms::Vec3)) == 0;
}

}  // namespace tms_test

TEST_CASE_TEMPLATE("Hertz: head-on elastic impact matches the closed-form overlap, force and duration", B,
                   TMS_TEST_BACKENDS) {
  const double R = 1e-3, E = 1e9, nu = 0.3, rho = 2500, v0 = 0.5;
  const auto law = tms::HertzMindlin::make(E, nu, 1.0, 0.0);
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * R * R * R;
  const double Es = law.effective_youngs_modulus, Rs = R / 2, ms = m / 2;
  const double d_max = std::pow(15.0 * ms * v0 * v0 / (16.0 * Es * std::sqrt(Rs)), 0.4);
  const double F_max = 4.0 / 3.0 * Es * std::sqrt(Rs) * std::pow(d_max, 1.5);
  // t_c = 2 (d_max / v0) * int_0^1 dx / sqrt(1 - x^(5/2)) = (4/5) B(2/5, 1/2) d_max / v0
  const double t_c = 0.8 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) * d_max / v0;

  tms::SimulationConfig cfg;
  cfg.density = rho;
  cfg.time_step = t_c / 2000;
  tms::Simulation<B, tms::HertzMindlin> sim(B{}, tms_test::head_on_pair(R, v0, 1e-9), law, {}, cfg);
  double seen_overlap = 0, seen_force = 0, in_contact = 0;
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    const auto x = tms::to_host(sim.backend(), sim.arrays().position);
    const auto f = tms::to_host(sim.backend(), sim.arrays().force);
    const double overlap = 2 * R - tms::norm(x[1] - x[0]);
    seen_overlap = std::max(seen_overlap, overlap);
    seen_force = std::max(seen_force, tms::norm(f[1]));
    if (tms::norm(f[1]) > 0) in_contact += cfg.time_step;
  }
  CHECK(seen_overlap == tms_test::rel(d_max).epsilon(0.01));
  CHECK(seen_force == tms_test::rel(F_max).epsilon(0.01));
  CHECK(in_contact == tms_test::rel(t_c).epsilon(0.01));
  const auto p = sim.particles();
  CHECK(p.velocity[1].x - p.velocity[0].x == tms_test::rel(v0).epsilon(0.005));  // elastic: speed returns
}

TEST_CASE_TEMPLATE("Hertz: the coefficient of restitution is reproduced", B, TMS_TEST_BACKENDS) {
  const double R = 1e-4, v0 = 0.2;
  for (double e : {0.1, 0.5, 0.9}) {
    CAPTURE(e);
    const auto law = tms::HertzMindlin::make(3.8e11, 0.23, e, 0.5);
    const double m = 3950 * 4.0 / 3.0 * std::numbers::pi * R * R * R;
    const double Es = law.effective_youngs_modulus;
    const double d_max = std::pow(15.0 * (m / 2) * v0 * v0 / (16.0 * Es * std::sqrt(R / 2)), 0.4);
    tms::SimulationConfig cfg;
    cfg.time_step = 2.94 * d_max / v0 / 1000;
    tms::Simulation<B, tms::HertzMindlin> sim(B{}, tms_test::head_on_pair(R, v0, 1e-12), law, {}, cfg);
    sim.run(3000);
    const auto p = sim.particles();
    const double v_after = p.velocity[1].x - p.velocity[0].x;
    CHECK(v_after == tms_test::rel(e * v0).epsilon(0.01));
  }
}

TEST_CASE_TEMPLATE("Hertz-Mindlin: linear and angular momentum are conserved in a colliding, spinning cloud",
                   B, TMS_TEST_BACKENDS) {
  const double R = 1e-4;
  auto ps = tms_test::random_cloud(300, R, 42, 0.25);
  const auto law = tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.4);
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 2e-7;
  tms::Simulation<B, tms::HertzMindlin> sim(B{}, ps, law, {}, cfg);
  const tms::Vec3 P0 = sim.linear_momentum(), L0 = sim.angular_momentum();
  double p_scale = 0, l_scale = 0;
  {
    const double m = 2500 * 4.0 / 3.0 * std::numbers::pi * R * R * R;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      p_scale += m * tms::norm(ps.velocity[i]);
      l_scale += m * tms::norm(tms::cross(ps.position[i], ps.velocity[i])) + 0.4 * m * R * R * tms::norm(ps.angular_velocity[i]);
    }
  }
  sim.run(4000);
  // the run must have had collisions with friction for the check to mean something
  std::size_t touching = 0;
  for (const auto& c : sim.contacts()) touching += c.active;
  const tms::Vec3 P1 = sim.linear_momentum(), L1 = sim.angular_momentum();
  CHECK(sim.neighbor_builds() > 1);
  CHECK(touching > 0);
  CHECK(tms::norm(P1 - P0) < 1e-13 * p_scale);
  CHECK(tms::norm(L1 - L0) < 1e-13 * l_scale);
}

TEST_CASE_TEMPLATE("Hertz-Mindlin: a pair created overlapped is stress-free (plastic overlap = initial overlap)",
                   B, TMS_TEST_BACKENDS) {
  const double R = 1e-7;
  tms::ParticleSet ps;
  ps.add({0, 0, 0}, R);
  ps.add({2 * R - 0.03 * R, 0, 0}, R);  // 3 % overlap, as in a green body
  tms::SimulationConfig cfg;
  cfg.mass_scale = 1.8e19;
  cfg.time_step = 1e-3;
  tms::Simulation<B, tms::HertzMindlin> sim(B{}, ps, tms::HertzMindlin::make(3.8e11, 0.23, 0.1), {}, cfg);
  const auto c0 = sim.contacts();
  REQUIRE(c0.size() == 1);
  CHECK(c0[0].state.plastic_overlap == tms_test::rel(0.03 * R).epsilon(1e-12));
  sim.run(100);
  const auto p = sim.particles();
  const auto f = tms::to_host(sim.backend(), sim.arrays().force);
  CHECK(tms::norm(f[0]) == 0.0);
  CHECK(tms::norm(f[1]) == 0.0);
  CHECK(p.position[1].x - p.position[0].x == 2 * R - 0.03 * R);
}

TEST_CASE_TEMPLATE("Simulation: repeat runs are bit-identical, with rebuilds and at any thread count", B,
                   TMS_TEST_BACKENDS) {
  const auto ps = tms_test::random_cloud(400, 1e-4, 7, 0.25);
  const auto law = tms::HertzMindlin::make(1e8, 0.3, 0.3, 0.5);
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 2e-7;
  auto run = [&](B backend, double skin) {
    cfg.skin = skin;
    tms::Simulation<B, tms::HertzMindlin> sim(backend, ps, law, {}, cfg);
    sim.run(1500);
    return std::make_pair(sim.particles(), sim.neighbor_builds());
  };
  const auto [a, builds_a] = run(B{}, 2e-5);
  const auto [b, builds_b] = run(B{}, 2e-5);
  CHECK(tms_test::bitwise_equal(a.position, b.position));
  CHECK(tms_test::bitwise_equal(a.angular_velocity, b.angular_velocity));
  // A larger skin lists more pairs and rebuilds less often; contact state carried across rebuilds
  // by pair must give the very same trajectory.
  const auto [c, builds_c] = run(B{}, 8e-5);
  CHECK(builds_a > builds_c);
  CHECK(tms_test::bitwise_equal(a.position, c.position));
  CHECK(tms_test::bitwise_equal(a.velocity, c.velocity));
  if constexpr (std::is_same_v<B, tms::OpenMP>) {
    // large enough for the loops to run in parallel
    const auto big = tms_test::lattice_cloud(6000, 1e-4, 8);
    auto run_threads = [&](int threads) {
      tms::Simulation<B, tms::HertzMindlin> sim(tms::OpenMP{threads}, big, law, {}, cfg);
      sim.run(150);
      return sim.particles();
    };
    const auto one = run_threads(1), two = run_threads(2);
    CHECK(tms_test::bitwise_equal(one.position, two.position));
    CHECK(tms_test::bitwise_equal(one.angular_velocity, two.angular_velocity));
  }
}

TEST_CASE_TEMPLATE("Simulation: this backend agrees with the OpenMP host backend", B, TMS_TEST_BACKENDS) {
  const auto ps = tms_test::random_cloud(300, 1e-4, 11, 0.2);
  const auto law = tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.5);
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 2e-7;
  tms::Simulation<B, tms::HertzMindlin> dev(B{}, ps, law, {}, cfg);
  tms::Simulation<tms::OpenMP, tms::HertzMindlin> host(tms::OpenMP{}, ps, law, {}, cfg);
  dev.run(500);
  host.run(500);
  const auto a = dev.particles(), b = host.particles();
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, tms::norm(a.position[i] - b.position[i]) / tms::norm(b.position[i]));
    worst = std::max(worst, tms::norm(a.velocity[i] - b.velocity[i]) / (tms::norm(b.velocity[i]) + 1e-30));
  }
  MESSAGE("backend " << std::string(B::name) << ": largest relative difference to OpenMP " << worst);
  CHECK(worst < 1e-12);
}

TEST_CASE_TEMPLATE("Simulation: an unstable time step stops the run with a message", B, TMS_TEST_BACKENDS) {
  auto ps = tms_test::head_on_pair(1e-4, 1.0, 1e-7);
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-5;  // ~100 times the Hertz contact time
  cfg.guard_interval = 1;
  tms::Simulation<B, tms::HertzMindlin> sim(B{}, ps, tms::HertzMindlin::make(3.8e11, 0.23, 0.9), {}, cfg);
  CHECK_THROWS_AS(sim.run(2000), tms::InstabilityError);
  bool named = false;
  try {
    tms::Simulation<B, tms::HertzMindlin> again(B{}, ps, tms::HertzMindlin::make(3.8e11, 0.23, 0.9), {}, cfg);
    again.run(2000);
  } catch (const tms::InstabilityError& e) {
    named = std::string(e.what()).find("time step") != std::string::npos;
  }
  CHECK(named);
}

TEST_CASE("Simulation: bad configuration values are refused with the key and the range") {
  using HostSim = tms::Simulation<tms::OpenMP, tms::HertzMindlin>;
  tms::SimulationConfig cfg;
  cfg.time_step = -1;
  auto ps = tms_test::head_on_pair(1e-4, 1.0, 1e-7);
  const auto law = tms::HertzMindlin::make(1e9, 0.3, 0.5);
  auto make = [&] { HostSim sim(tms::OpenMP{}, ps, law, {}, cfg); };
  CHECK_THROWS_WITH_AS(make(), doctest::Contains("time_step"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(tms::HertzMindlin::make(1e9, 0.6, 0.5), doctest::Contains("poisson_ratio"), std::invalid_argument);
  ps.radius[1] = -1;
  cfg.time_step = 1e-6;
  CHECK_THROWS_WITH_AS(make(), doctest::Contains("radius"), std::invalid_argument);
}

namespace tms_test {
struct LawWithoutEval {
  struct Params {};
  struct State {};
  static tms::ContactForce evaluate(const Params&, const tms::ContactGeometry&, State&) { return {}; }
};
struct LawWithoutState {
  struct Params {};
  static tms::ContactForce eval(const Params&, const tms::ContactGeometry&, int&) { return {}; }
};
struct MechanismWithoutParams {
  static double heat_into_i(const tms::ContactGeometry&) { return 0; }
};
}  // namespace tms_test

TEST_CASE("Concepts: broken policies are rejected, the shipped ones accepted") {
  static_assert(tms::ContactLaw<tms::HertzMindlin>);
  static_assert(tms::ContactLaw<tms::NoForce>);
  static_assert(!tms::ContactLaw<tms_test::LawWithoutEval>);
  static_assert(!tms::ContactLaw<tms_test::LawWithoutState>);
  static_assert(!tms::ThermalMechanism<tms_test::MechanismWithoutParams>);
  static_assert(tms::Backend<tms::OpenMP>);
  static_assert(!tms::Backend<int>);
  static_assert(tms::Integrator<tms::Leapfrog> && tms::Integrator<tms::Frozen>);
  static_assert(tms::HeatModel<tms::NoHeat>);
}

TEST_CASE_TEMPLATE("ParticleArrays: a const one gives a read-only view of the same fields", B, TMS_TEST_BACKENDS) {
  using Arrays = tms::ParticleArrays<B>;
  static_assert(std::is_same_v<decltype(std::declval<Arrays&>().view()), tms::ParticleView>);
  static_assert(std::is_same_v<decltype(std::declval<const Arrays&>().view()), tms::ConstParticleView>);
  static_assert(std::is_same_v<decltype(tms::ConstParticleView::position), const tms::Vec3*>);
  static_assert(std::is_same_v<decltype(tms::ConstParticleView::flags), const unsigned*>);
  static_assert(std::is_convertible_v<tms::ParticleView, tms::ConstParticleView>);
  static_assert(!std::is_convertible_v<tms::ConstParticleView, tms::ParticleView>);
  B backend{};
  Arrays a;
  a.assign(backend, tms_test::head_on_pair(1e-4, 0.1, 1e-6), 2500, 1);
  const tms::ParticleView w = a.view();
  const tms::ConstParticleView r = std::as_const(a).view(), c = w;
  // The same pointers in the same order (a conversion that mixed two fields up fails here).
  static_assert(sizeof(tms::ConstParticleView) == sizeof(tms::ParticleView));
  CHECK(std::memcmp(&r, &w, sizeof w) == 0);
  CHECK(std::memcmp(&c, &w, sizeof w) == 0);
  CHECK(r.size == 2);
  CHECK(w.position == tms::raw(a.position));
  CHECK(w.flags == tms::raw(a.flags));
}

TEST_CASE_TEMPLATE("Simulation: a run resumed from a checkpoint continues bit-identically", B, TMS_TEST_BACKENDS) {
  const auto ps = tms_test::random_cloud(300, 1e-4, 21, 0.25);
  const auto law = tms::HertzMindlin::make(1e8, 0.3, 0.4, 0.5);
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 2e-7;
  using Sim = tms::Simulation<B, tms::HertzMindlin>;
  Sim straight(B{}, ps, law, {}, cfg);
  straight.run(2000);
  Sim first(B{}, ps, law, {}, cfg);
  first.run(1000);
  const auto cp = first.checkpoint();
  CHECK(!cp.contacts.empty());  // there is contact state to carry
  Sim resumed(B{}, cp, law, {}, cfg);
  CHECK(resumed.step_count() == 1000);
  resumed.run(1000);
  const auto a = straight.particles(), b = resumed.particles();
  CHECK(tms_test::bitwise_equal(a.position, b.position));
  CHECK(tms_test::bitwise_equal(a.angular_velocity, b.angular_velocity));
  CHECK(straight.time() == resumed.time());
}
