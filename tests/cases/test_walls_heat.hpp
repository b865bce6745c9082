// Heat to isothermal walls on its own clock (tms::HeatSubsteps, tms/core/heat_substeps.hpp) on every
// backend: a sphere on an isothermal floor at a step 3.5 times its explicit limit C/G takes the
// sub-steps the wall's conductance asks for (the wall counts in the limit), follows the discrete closed
// form (1 - h G / C)^n of its sub-steps, the continuous exp(-G t / C) to O(h), and the explicit update
// at a small step; the wall reports the step's mean heat flow, which the particle's heat content
// balances; one sub-step is the explicit update bit for bit (two spheres on two isothermal walls at
// different temperatures and on each other, both schedules, with the walls' heat flows).
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>

#include "cases/test_core_mechanics.hpp"  // tms_test::bitwise_equal
#include "support/approx.hpp"

namespace tms_test_walls_heat {

using Heat = tms::Heat<tms::ConstantProperties, tms::Conduction>;
using Floor = tms::Walls<tms::Plane>;

// A sphere of radius R at T0 pressed delta into an isothermal floor at Tw, conduction only (f_res = 1).
struct OnFloor {
  double R = 1e-4, delta = 2e-6, rho = 3950, T0 = 300, Tw = 1000, kappa_w = 10.0, S_l = 0.5;
  Heat::Params heat() const {
    Heat::Params h;
    h.properties = {767, 32.9};
    h.mechanism<tms::Conduction>().minimum_factor = 1.0;
    h.mechanism<tms::Conduction>().length_scaling = S_l;
    return h;
  }
  double C() const { return rho * 4.0 / 3.0 * std::numbers::pi * R * R * R * 767; }
  double G() const {  // 2 r_c S_l f_res kappa_iw, r_c = sqrt(4 R delta) (the wall's R* = R), f_res = 1
    return 2 * std::sqrt(4 * R * delta) * S_l * (2 * 32.9 * kappa_w / (32.9 + kappa_w));
  }
  tms::ParticleSet particles() const {
    tms::ParticleSet ps;
    ps.add({0, 0, R - delta}, R, {}, {}, T0);
    return ps;
  }
  tms::WallSet<tms::Plane> walls() const {
    tms::WallSet<tms::Plane> w;
    w.add(tms::Plane{{0, 0, 0}, {0, 0, 1}}, {}, 0, tms::WallThermal::isothermal(Tw, kappa_w));
    return w;
  }
  tms::SimulationConfig config(double dt) const {
    tms::SimulationConfig cfg;
    cfg.density = rho;
    cfg.time_step = dt;
    return cfg;
  }
};

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace tms_test_walls_heat

TEST_CASE_TEMPLATE("Walls: heat to an isothermal wall in sub-steps 3.5x beyond the explicit limit follows the closed form",
                   B, TMS_TEST_BACKENDS) {
  using namespace tms_test_walls_heat;
  const OnFloor f;
  const double C = f.C(), G = f.G(), limit = C / G;
  const double dt = 3.5 * limit;
  // The explicit update refuses the step: the wall's conductance binds.
  using Explicit = tms::Simulation<B, tms::NoForce, tms::Frozen, Heat, Floor>;
  CHECK_THROWS_AS(Explicit(B{}, f.particles(), {}, f.heat(), f.config(dt), f.walls()), tms::InstabilityError);
  // Sub-steps of a hundredth of the limit (SafetyPercent = 1): about 350 of them per step.
  using Sub = tms::Simulation<B, tms::NoForce, tms::Frozen, Heat, Floor, tms::HeatSubsteps<512, 1>>;
  Sub sim(B{}, f.particles(), {}, f.heat(), f.config(dt), f.walls());
  sim.run(1);
  const double T = sim.particles().temperature[0];
  const tms::HeatSubstepStats& s = sim.heat_substeps();
  CHECK(s.last_limit == tms_test::rel(limit).epsilon(1e-12));  // the wall's conductance counts in the limit
  CHECK(s.last >= 350);
  CHECK(s.last <= 351);
  const double n = static_cast<double>(s.last), h = dt / n;
  // The sub-steps' discrete closed form, T - T_w = (T_0 - T_w) (1 - h G / C)^n, to rounding ...
  CHECK(T - f.Tw == tms_test::rel((f.T0 - f.Tw) * std::pow(1 - h * G / C, n)).epsilon(1e-9));
  // ... the continuous decay exp(-G t / C) within O(h) (here 1.8 %), ...
  const double exact = (f.T0 - f.Tw) * std::exp(-G * dt / C);
  CHECK(T - f.Tw == tms_test::rel(exact).epsilon(0.025));
  CHECK(std::abs(T - f.Tw) < 0.04 * (f.Tw - f.T0));  // 3.5 time constants: within 4 % of the wall's
  // ... and the explicit update at a step of a hundredth of the limit, over the same time.
  Explicit small(B{}, f.particles(), {}, f.heat(), f.config(dt / 350), f.walls());
  small.run(350);
  CHECK(T - f.Tw == tms_test::rel(small.particles().temperature[0] - f.Tw).epsilon(2e-3));
  // The wall reports the step's mean heat flow, which the particle's heat content balances.
  sim.run(1);
  CHECK(s.steps == 2);
  const double T2 = sim.particles().temperature[0];
  const tms::WallReport r = sim.walls().report(0);
  CHECK(r.heat_flow < 0);
  CHECK(r.heat_flow == tms_test::rel(-C * (T2 - T) / dt).epsilon(1e-9));
  const auto q = tms::to_host(sim.backend(), sim.arrays().heat_flow);
  CHECK(q[0] == tms_test::rel(-r.heat_flow).epsilon(1e-12));
}

TEST_CASE_TEMPLATE("Walls: heat to isothermal walls in one sub-step is the explicit update bit for bit", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_walls_heat;
  const OnFloor f;
  // Two spheres side by side on a floor at 1000 K and each under a lid at 500 K, touching each other.
  tms::ParticleSet ps;
  const double R = f.R, d = f.delta;
  ps.add({0, 0, R - d}, R, {}, {}, 300.0);
  ps.add({1.85 * R, 0, 0.9 * R - d}, 0.9 * R, {}, {}, 700.0);
  tms::WallSet<tms::Plane> walls;
  walls.add(tms::Plane{{0, 0, 0}, {0, 0, 1}}, {}, 0, tms::WallThermal::isothermal(1000.0, 10.0));
  walls.add(tms::Plane{{0, 0, 2 * R - 2 * d}, {0, 0, -1}}, {}, 0, tms::WallThermal::isothermal(500.0, 40.0));
  const double dt = 0.05 * f.C() / f.G();  // within the explicit limit: one sub-step
  auto check = [&](auto explicit_sim, auto substepped) {
    explicit_sim.run(100);
    substepped.run(100);
    CHECK(substepped.heat_substeps().most == 1);
    const tms::ParticleSet a = explicit_sim.particles(), b = substepped.particles();
    CHECK(same_bits(a.temperature, b.temperature));
    CHECK(a.temperature[0] > 300.0);  // it has warmed (toward the walls and the other sphere)
    CHECK(same_bits(tms::to_host(explicit_sim.backend(), explicit_sim.arrays().heat_flow),
                    tms::to_host(substepped.backend(), substepped.arrays().heat_flow)));
    for (int w = 0; w < 2; ++w) {
      const double qa = explicit_sim.walls().report(w).heat_flow, qb = substepped.walls().report(w).heat_flow;
      CHECK(std::memcmp(&qa, &qb, sizeof qa) == 0);
      CHECK(qa != 0.0);
    }
  };
  using L = tms::NoForce;
  check(tms::Simulation<B, L, tms::Frozen, Heat, Floor, tms::GatherSchedule>(B{}, ps, {}, f.heat(), f.config(dt), walls),
        tms::Simulation<B, L, tms::Frozen, Heat, Floor, tms::GatherSchedule, tms::HeatSubsteps<>>(B{}, ps, {}, f.heat(),
                                                                                                  f.config(dt), walls));
  check(tms::Simulation<B, L, tms::Frozen, Heat, Floor, tms::FusedSchedule>(B{}, ps, {}, f.heat(), f.config(dt), walls),
        tms::Simulation<B, L, tms::Frozen, Heat, Floor, tms::FusedSchedule, tms::HeatSubsteps<>>(B{}, ps, {}, f.heat(),
                                                                                                 f.config(dt), walls));
}
