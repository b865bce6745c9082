// Heat on its own clock (tms::HeatSubsteps, tms/core/heat_substeps.hpp) on every backend: one sub-step
// is the explicit update bit for bit (a TMS firing across T_min with every heat mechanism, both
// schedules); several sub-steps follow the closed form of the discrete two-body exchange and conserve
// heat; a step far beyond the explicit limit stays stable where the explicit update is refused; a
// mis-set conduction scaling is refused with what to change.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>

#include "cases/test_core_schedule.hpp"  // tms_test_schedule::green_body_across_t_min

namespace tms_test_substeps {

inline bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Two spheres of radii R1, R2 overlapping by delta, at 300 K and 700 K, conduction only (f_res = 1).
struct TwoBodies {
  double R1 = 1e-4, R2 = 3e-4, delta = 2e-6, rho = 3950, cp = 767, kappa = 32.9;
  tms::ParticleSet particles() const {
    tms::ParticleSet ps;
    ps.add({0, 0, 0}, R1, {}, {}, 300.0);
    ps.add({R1 + R2 - delta, 0, 0}, R2, {}, {}, 700.0);
    return ps;
  }
  double C1() const { return rho * 4.0 / 3.0 * 3.14159265358979323846 * R1 * R1 * R1 * cp; }
  double C2() const { return rho * 4.0 / 3.0 * 3.14159265358979323846 * R2 * R2 * R2 * cp; }
  double G(double S_l) const {
    const double Rs = R1 * R2 / (R1 + R2);
    return 2.0 * std::sqrt(4.0 * Rs * delta) * S_l * kappa;
  }
};

using Heat = tms::Heat<tms::ConstantProperties, tms::Conduction>;
inline Heat::Params two_body_heat(double S_l) {
  Heat::Params h;
  h.properties = {767, 32.9};
  h.mechanism<tms::Conduction>().minimum_factor = 1.0;
  h.mechanism<tms::Conduction>().length_scaling = S_l;
  return h;
}

}  // namespace tms_test_substeps

TEST_CASE_TEMPLATE("Heat sub-steps: one sub-step is the explicit update bit for bit (TMS firing, every heat mechanism)", B,
                   TMS_TEST_BACKENDS) {
  using Law = tms::TmsContact<>;
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction, tms::Radiation, tms::Convection>;
  const Law::Params law = Law::make();
  const tms::ParticleSet ps = tms_test_schedule::green_body_across_t_min<B>(law.selector.minimum_temperature);
  Heat::Params heat;
  heat.mechanism<tms::Conduction>().length_scaling = 1.21e-6;
  heat.mechanism<tms::Radiation>().area_scaling = 1.1e-3;
  heat.mechanism<tms::Convection>().area_scaling = 1.1e-3;
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;  // below the explicit limit: one sub-step
  cfg.mass_scale = 1.8e19;
  cfg.environment_temperature = law.selector.minimum_temperature + 60;
  auto check = [&](auto explicit_sim, auto substepped) {
    explicit_sim.run(400);
    substepped.run(400);
    CHECK(substepped.heat_substeps().most == 1);
    CHECK(substepped.heat_substeps().steps == 400);
    const tms::ParticleSet a = explicit_sim.particles(), b = substepped.particles();
    CHECK(tms_test_substeps::same_bits(a.temperature, b.temperature));
    CHECK(tms_test::bitwise_equal(a.position, b.position));
    CHECK(tms_test::bitwise_equal(a.velocity, b.velocity));
    CHECK(tms_test_substeps::same_bits(tms::to_host(explicit_sim.backend(), explicit_sim.arrays().heat_flow),
                                       tms::to_host(substepped.backend(), substepped.arrays().heat_flow)));
  };
  check(tms::Simulation<B, Law, Heat, tms::GatherSchedule>(B{}, ps, law, heat, cfg),
        tms::Simulation<B, Law, Heat, tms::GatherSchedule, tms::HeatSubsteps<>>(B{}, ps, law, heat, cfg));
  check(tms::Simulation<B, Law, Heat, tms::FusedSchedule>(B{}, ps, law, heat, cfg),
        tms::Simulation<B, Law, Heat, tms::FusedSchedule, tms::HeatSubsteps<>>(B{}, ps, law, heat, cfg));
}

TEST_CASE_TEMPLATE("Heat sub-steps: beyond the explicit limit, the discrete closed form, conserved and stable", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_substeps;
  const TwoBodies two;
  const double S_l = 1.0, G = two.G(S_l), C1 = two.C1(), C2 = two.C2();
  const double limit = std::min(C1, C2) / G;  // min_i C_i / sum_j G_ij
  tms::SimulationConfig cfg;
  cfg.density = two.rho;
  cfg.time_step = 4.3 * limit;  // ceil(4.3 / 0.9) = 5 sub-steps
  using Sub = tms::Simulation<B, tms::NoForce, tms::Frozen, Heat, tms::HeatSubsteps<>>;
  Sub sim(B{}, two.particles(), {}, two_body_heat(S_l), cfg);
  CHECK(sim.max_stable_heat_step() == tms_test::rel(limit).epsilon(1e-12));
  const double Q0 = C1 * 300 + C2 * 700;
  sim.run(1);
  CHECK(sim.heat_substeps().last == 5);
  tms::ParticleSet p = sim.particles();
  // Each sub-step of h = dt/5 multiplies T2 - T1 by 1 - h G (1/C1 + 1/C2), exactly (to rounding); the
  // bound keeps it stable (|factor| < 1), not monotone.
  const double h = cfg.time_step / 5, factor = 1.0 - h * G * (1 / C1 + 1 / C2);
  CHECK(std::abs(factor) < 1);
  CHECK(p.temperature[1] - p.temperature[0] == tms_test::rel(400.0 * std::pow(factor, 5)).epsilon(1e-9));
  // The step's mean heat flow: into the cold body as much as out of the hot one.
  const auto q = tms::to_host(sim.backend(), sim.arrays().heat_flow);
  CHECK(q[0] > 0);
  CHECK(q[0] == tms_test::rel(-q[1]).epsilon(1e-12));
  sim.run(20);
  p = sim.particles();
  CHECK(sim.heat_substeps().steps == 21);
  CHECK(sim.heat_substeps().mean() == 5.0);
  CHECK(C1 * p.temperature[0] + C2 * p.temperature[1] == tms_test::rel(Q0).epsilon(1e-14));  // conserved
  CHECK(std::abs(p.temperature[1] - p.temperature[0]) < 1e-9);  // and settled at the mean
  // With sub-steps of a tenth of the limit (SafetyPercent = 10), 43 of them follow the continuous
  // solution exp(-G (1/C1 + 1/C2) t) to O(h).
  using Fine = tms::Simulation<B, tms::NoForce, tms::Frozen, Heat, tms::HeatSubsteps<64, 10>>;
  Fine fine(B{}, two.particles(), {}, two_body_heat(S_l), cfg);
  fine.run(1);
  CHECK(fine.heat_substeps().last == 43);
  const tms::ParticleSet f = fine.particles();
  const double exact = 400.0 * std::exp(-G * (1 / C1 + 1 / C2) * cfg.time_step);
  const double hf = cfg.time_step / 43;
  CHECK(f.temperature[1] - f.temperature[0] == tms_test::rel(400.0 * std::pow(1.0 - hf * G * (1 / C1 + 1 / C2), 43)).epsilon(1e-9));
  CHECK(f.temperature[1] - f.temperature[0] == tms_test::rel(exact).epsilon(0.25));
  // The same step integrated explicitly is refused (it would diverge).
  using Explicit = tms::Simulation<B, tms::NoForce, tms::Frozen, Heat>;
  CHECK_THROWS_AS(Explicit(B{}, two.particles(), {}, two_body_heat(S_l), cfg), tms::InstabilityError);
}

TEST_CASE_TEMPLATE("Heat sub-steps: a mis-set conduction scaling needs more sub-steps than allowed and is refused", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_substeps;
  const TwoBodies two;
  const double limit = std::min(two.C1(), two.C2()) / two.G(1.0);
  tms::SimulationConfig cfg;
  cfg.density = two.rho;
  cfg.time_step = 4.3 * limit;
  // S_l 100 times too large: the limit falls 100-fold, 478 sub-steps, above HeatSubsteps<64>'s bound.
  using Sub = tms::Simulation<B, tms::NoForce, tms::Frozen, Heat, tms::HeatSubsteps<64>>;
  CHECK_THROWS_WITH_AS(Sub(B{}, two.particles(), {}, two_body_heat(100.0), cfg),
                       doctest::Contains("conduction scaling S_l"), tms::InstabilityError);
  // Within the bound it runs.
  using Wide = tms::Simulation<B, tms::NoForce, tms::Frozen, Heat, tms::HeatSubsteps<1000>>;
  Wide wide(B{}, two.particles(), {}, two_body_heat(100.0), cfg);
  wide.run(2);
  CHECK(wide.heat_substeps().last == 478);
}
