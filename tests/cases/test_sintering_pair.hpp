// Two spheres under the TMS law on every backend (MODEL.md 3.2, 3.3): the free-pair sintering law at
// 1350 C and 1250 C up to delta_max and the smooth settling beyond it, the tangential viscous damping
// rate, Hertz-Mindlin below T_min, and the regime switch at the step the mean temperature crosses T_min.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "test_sintering_laws.hpp"
#include "tms/contact/hertz_mindlin.hpp"
#include "tms/contact/timescales.hpp"
#include "tms/contact/tms_law.hpp"
#include "tms/core/simulation.hpp"
#include "tms/thermal/heat_model.hpp"
#include "tms/thermal/properties.hpp"

namespace tms_test_sintering {

// Heats (rate > 0) or cools flagged particles at a fixed rate: with constant c_p, dT/dt = rate exactly
// (Q = rho V c_p rate, and eq. 11 divides by the same rho V c_p). Imposes a furnace ramp on the
// particles themselves.
struct UniformRamp {
  struct Params {
    double rate = 0;               // dT/dt [K/s]
    double density = 3950;         // must equal SimulationConfig::density [kg/m^3]
    double heat_capacity = 767;    // must equal ConstantProperties' c_p [J/(kg K)]
    unsigned flags = tms::flag::outer;  // particles with any of these flags follow the ramp
  };
  static TMS_HD TMS_INLINE double heat(const Params& p, const tms::SurfaceContext& c) {
    if (!(c.flags & p.flags)) return 0.0;
    return p.rate * p.density * 4.0 / 3.0 * std::numbers::pi * c.radius * c.radius * c.radius * p.heat_capacity;
  }
};
using RampHeat = tms::Heat<tms::ConstantProperties, UniformRamp>;

inline RampHeat::Params ramp_heat(double rate) {
  RampHeat::Params h;
  h.properties.heat_capacity = 767;
  h.mechanism<UniformRamp>().rate = rate;
  h.mechanism<UniformRamp>().heat_capacity = 767;
  return h;
}

inline tms::SimulationConfig model_config(double dt = 1e-3) {
  tms::SimulationConfig c;
  c.time_step = dt;
  c.mass_scale = 1.8e19;  // the paper's S_m
  c.density = 3950;
  return c;
}

// Two equal spheres on the x axis overlapping by `overlap`, at rest, both at temperature T.
inline tms::ParticleSet two_spheres(double R, double overlap, double T_i, double T_j) {
  tms::ParticleSet ps;
  const double d = 2 * R - overlap;
  ps.add({-0.5 * d, 0, 0}, R, {}, {}, T_i);
  ps.add({0.5 * d, 0, 0}, R, {}, {}, T_j);
  return ps;
}

inline double pair_overlap(const tms::ParticleSet& p) {
  return p.radius[0] + p.radius[1] - tms::norm(p.position[1] - p.position[0]);
}

// delta_rep = x where the repulsion 2/3 S_n(delta_max + x) x balances the attraction (MODEL.md 3.3).
inline double settling_excess(const tms::TmsContact<>::Params& p, double R) {
  const double attraction = tms::ParhamiMcMeeking::attraction(p.sintering, R), dmax = 0.32 * R;
  double x = 0;
  for (int k = 0; k < 60; ++k)
    x = attraction / (2.0 / 3.0 * 2.0 * p.repulsion.effective_youngs_modulus * std::sqrt(0.5 * R * (dmax + x)));
  return x;
}

// Two free spheres from the green overlap 2.97 % R at temperature T: delta^3 = delta_0^3 + 3 alpha
// gamma_s Delta_b t / (2R) within 2 % after `lag` seconds until delta_max, then settling at
// delta_max + x (balance of attraction and repulsion) with no chatter.
template <class B>
void check_free_pair(double T, double dt, double lag) {
  using Law = tms::TmsContact<>;
  const Law::Params law = Law::make();
  const double R = radius, d0 = 0.0297 * R, dmax = 0.32 * R;
  const double D = tms::ParhamiMcMeeking::diffusion_parameter(law.sintering, T);
  const double K = 3.0 * law.sintering.alpha * law.sintering.surface_energy * D / (2.0 * R);  // d(delta^3)/dt
  const double t_max = (dmax * dmax * dmax - d0 * d0 * d0) / K;
  tms::Simulation<B, Law> sim(B{}, two_spheres(R, d0, T, T), law, {}, model_config(dt));

  const std::size_t chunk = static_cast<std::size_t>(std::lround(0.1 / dt));  // sample every 0.1 s
  double worst = 0, worst_t = 0;
  std::size_t compared = 0;
  while (true) {
    sim.run(chunk);
    const double delta = pair_overlap(sim.particles());
    if (delta >= dmax) break;
    REQUIRE(sim.time() < 1.1 * t_max);
    if (sim.time() < lag) continue;
    const double law_delta = std::cbrt(d0 * d0 * d0 + K * sim.time());
    const double err = std::fabs(delta / law_delta - 1.0);
    if (err > worst) worst = err, worst_t = sim.time();
    ++compared;
  }
  INFO("worst relative deviation from the delta^3 law: " << worst << " at t = " << worst_t << " s");
  CHECK(compared > 100);
  CHECK(worst < 0.02);
  CHECK(sim.time() == tms_test::rel(t_max).epsilon(0.02));  // reaches delta_max when the law says

  // settling beyond delta_max: overdamped (c_n >> 2 sqrt(k m*)), so it creeps in without overshoot,
  // with time constant tau = c_n / k, k = 2/3 S_n (0.62 s at 1350 C, 5.8 s at 1250 C)
  const double x = settling_excess(law, R);
  const double attraction = tms::ParhamiMcMeeking::attraction(law.sintering, R);
  const double k_rep = 2.0 / 3.0 * 2.0 * law.repulsion.effective_youngs_modulus * std::sqrt(0.5 * R * dmax);
  const double tau = tms::ParhamiMcMeeking::normal_viscosity(law.sintering, 0.8 * R, D) / k_rep;
  sim.run(static_cast<std::size_t>(std::lround(10.0 * tau / dt)));
  int flips = 0;
  double previous_vn = 0, max_force = 0, min_delta = HUGE_VAL, max_delta = 0;
  const std::size_t watch = static_cast<std::size_t>(std::lround(2.0 * tau / dt));
  for (std::size_t k = 0; k < watch; k += 10) {
    sim.run(10);
    const tms::ParticleSet p = sim.particles();
    const double vn = (p.velocity[1] - p.velocity[0]).x;
    if (vn * previous_vn < 0) ++flips;
    previous_vn = vn;
    const std::vector<tms::Vec3> f = tms::to_host(sim.backend(), sim.arrays().force);
    max_force = std::fmax(max_force, tms::norm(f[1]));
    min_delta = std::fmin(min_delta, pair_overlap(p));
    max_delta = std::fmax(max_delta, pair_overlap(p));
  }
  const double delta = pair_overlap(sim.particles());
  INFO("settled at (delta - delta_max)/R = " << (delta - dmax) / R << ", balance " << x / R);
  CHECK(delta - dmax == tms_test::rel(x).epsilon(0.01));
  CHECK((max_delta - min_delta) < 0.01 * x);  // at rest, not oscillating about the balance
  CHECK(flips <= 1);
  CHECK(max_force < attraction);              // net explicit force bounded by the attraction
  const auto c = sim.contacts();
  REQUIRE(c.size() == 1);
  CHECK(c[0].state.regime == tms::Regime::sintering_repulsion);
}


// A straight chain of n equal spheres on the x axis, neighbours overlapping by `overlap`, at rest, at T.
inline tms::ParticleSet sphere_chain(std::size_t n, double R, double overlap, double T) {
  tms::ParticleSet ps;
  const double d = 2 * R - overlap;
  for (std::size_t k = 0; k < n; ++k) ps.add({(static_cast<double>(k) - 0.5 * static_cast<double>(n - 1)) * d, 0, 0}, R, {}, {}, T);
  return ps;
}

// A free chain of n spheres sintering at T from the green overlap 2.97 % R, to t_end: the ratio of its
// length's contraction to the quasi-static one, (n - 1) (delta(t) - delta_0) with every contact a free
// pair (the chain's ends carry no force, so no contact does: each follows the delta^3 law).
template <class B>
double chain_contraction_ratio(std::size_t n, double mass_scale, double dt, double t_end, double T) {
  using Law = tms::TmsContact<>;
  const Law::Params law = Law::make();
  const double R = radius, d0 = 0.0297 * R;
  const double D = tms::ParhamiMcMeeking::diffusion_parameter(law.sintering, T);
  const double K = 3.0 * law.sintering.alpha * law.sintering.surface_energy * D / (2.0 * R);  // d(delta^3)/dt
  tms::SimulationConfig cfg = model_config(dt);
  cfg.mass_scale = mass_scale;
  tms::Simulation<B, Law> sim(B{}, sphere_chain(n, R, d0, T), law, {}, cfg);
  const double length0 = 2 * R * static_cast<double>(n) - d0 * static_cast<double>(n - 1);
  sim.run(static_cast<std::size_t>(std::lround(t_end / dt)));
  const tms::ParticleSet p = sim.particles();
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const tms::Vec3& x : p.position) lo = std::fmin(lo, x.x), hi = std::fmax(hi, x.x);
  const double contraction = length0 - (hi - lo + 2 * R);
  const double quasi_static = static_cast<double>(n - 1) * (std::cbrt(d0 * d0 * d0 + K * sim.time()) - d0);
  return contraction / quasi_static;
}

}  // namespace tms_test_sintering

TEST_CASE_TEMPLATE("sintering: two free spheres at 1350 C follow the delta^3 law to delta_max, then settle smoothly", B,
                   TMS_TEST_BACKENDS) {
  // dt = 1e-3 s and S_m = 1.8e19 as the paper; m*/c_n = 2.7 s on the green neck: compare after 8 s
  tms_test_sintering::check_free_pair<B>(1350 + tms_test_sintering::celsius, 1e-3, 8.0);
}

TEST_CASE_TEMPLATE("sintering: two free spheres at 1250 C follow the delta^3 law to delta_max, then settle smoothly", B,
                   TMS_TEST_BACKENDS) {
  // 1740 s of sintering: dt = 1e-2 s keeps the test short (the step is ~100x below the Hertz period and
  // the viscosity is implicit; dt = 1e-3 s is the 1350 C case). m*/c_n = 0.28 s green.
  tms_test_sintering::check_free_pair<B>(1250 + tms_test_sintering::celsius, 1e-2, 3.0);
}

TEST_CASE_TEMPLATE("sintering: the tangential viscosity damps relative sliding at the rate c_t / m*", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_sintering;
  using Law = tms::TmsContact<>;
  Law::Params law = Law::make();
  law.sintering.surface_energy = 0;  // no attraction: the neck stays, only the dashpots act
  const double R = radius, delta = 0.0297 * R, T = 1250 + celsius;
  tms::ParticleSet ps = two_spheres(R, delta, T, T);
  const double u0 = 1e-12;  // sliding speed of j relative to i along y [m/s]
  ps.velocity[1] = {0, u0, 0};
  tms::Simulation<B, Law> sim(B{}, ps, law, {}, model_config());
  const double D = tms::ParhamiMcMeeking::diffusion_parameter(law.sintering, T);
  const double c_t = tms::ParhamiMcMeeking::tangential_viscosity(law.sintering, R, std::sqrt(2 * R * delta), D);
  const double m_eff = 0.5 * 1.8e19 * 3950 * 4.0 / 3.0 * std::numbers::pi * R * R * R;  // m*
  REQUIRE(m_eff / c_t == tms_test::rel(1.69).epsilon(0.01));  // relaxation time [s]
  for (int k = 1; k <= 20; ++k) {
    sim.run(100);
    const tms::ParticleSet p = sim.particles();
    const double u = p.velocity[1].y - p.velocity[0].y;
    CHECK(u / u0 == tms_test::rel(std::exp(-c_t * sim.time() / m_eff)).epsilon(1e-3));
    CHECK(0.5 * (p.velocity[0].y + p.velocity[1].y) == tms_test::rel(0.5 * u0).epsilon(1e-12));  // momentum
    CHECK(p.angular_velocity[0].z == 0.0);  // no torque from the sintering law
  }
}

TEST_CASE_TEMPLATE("sintering: below T_min a colliding pair moves exactly as under Hertz-Mindlin", B, TMS_TEST_BACKENDS) {
  using namespace tms_test_sintering;
  using Tms = tms::TmsContact<>;
  const Tms::Params law = Tms::make();
  const double R = radius, T = 1000 + celsius, v0 = 1e-7;
  tms::ParticleSet ps;  // oblique impact with spin: normal, tangential and rolling parts all act
  ps.add({-R - 0.05 * R, 0, 0}, R, {0.5 * v0, 0.2 * v0, 0}, {0, 0, 0.3 * v0 / R}, T);
  ps.add({R + 0.05 * R, 0.3 * R, 0}, R, {-0.5 * v0, 0, 0}, {}, T);
  tms::Simulation<B, Tms> tms_sim(B{}, ps, law, {}, model_config());
  tms::Simulation<B, tms::HertzMindlin> hm_sim(B{}, ps, law.elastic, {}, model_config());
  bool touched = false;
  for (int k = 0; k < 120; ++k) {
    tms_sim.run(10);
    hm_sim.run(10);
    const auto c = tms_sim.contacts();
    for (const auto& r : c)
      if (r.active) {
        touched = true;
        CHECK(r.state.regime == tms::Regime::elastic);
      }
  }
  REQUIRE(touched);
  const tms::ParticleSet a = tms_sim.particles(), b = hm_sim.particles();
  CHECK(a.velocity[0].x < 0.0);  // it bounced
  for (int i = 0; i < 2; ++i) {
    CHECK(tms::norm(a.position[i] - b.position[i]) < 1e-12 * R);
    CHECK(tms::norm(a.velocity[i] - b.velocity[i]) < 1e-9 * v0);
    CHECK(tms::norm(a.angular_velocity[i] - b.angular_velocity[i]) < 1e-9 * v0 / R);
  }
}

TEST_CASE_TEMPLATE("sintering: heating one particle across T_min switches the regime at the step T_bar crosses it", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_sintering;
  using Tms = tms::TmsContact<>;
  const Tms::Params law = Tms::make();
  const double R = radius, Tmin = law.selector.minimum_temperature, rate = 1000.0;  // 1 K per step
  // j stays 10 K below T_min; i starts 15.5 K below it: T_bar = T_min + (k - 25.5)/2 K at step k
  tms::ParticleSet ps = two_spheres(R, 0.0297 * R, Tmin - 15.5, Tmin - 10.0);
  ps.flags = {tms::flag::outer, 0u};
  tms::Simulation<B, Tms, RampHeat> sim(B{}, ps, law, ramp_heat(rate), model_config());
  int switched_at = -1;
  for (int k = 0; k < 40; ++k) {
    const tms::ParticleSet before = sim.particles();
    const double T_bar = 0.5 * (before.temperature[0] + before.temperature[1]);
    CHECK(before.temperature[1] == Tmin - 10.0);
    sim.step();
    const auto c = sim.contacts();
    REQUIRE(c.size() == 1);
    REQUIRE(c[0].active);
    CHECK(c[0].state.regime == (T_bar >= Tmin ? tms::Regime::sintering : tms::Regime::elastic));
    if (c[0].state.regime == tms::Regime::sintering && switched_at < 0) {
      switched_at = k;
      CHECK(c[0].state.elastic.plastic_overlap == tms_test::rel(pair_overlap(before)).epsilon(1e-9));
    }
  }
  CHECK(switched_at == 26);  // the 27th step sees T_i = T_min + 10.5 K, T_bar = T_min + 0.25 K
}

TEST_CASE_TEMPLATE("sintering: the time-scale report of a running simulation, and its refusal of an unstable step", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_sintering;
  using Law = tms::TmsContact<>;
  const double R = radius, T = 1350 + celsius;
  tms::Simulation<B, Law> sim(B{}, two_spheres(R, 0.0297 * R, T, T), Law::make(), {}, model_config());
  const tms::TimeScaleReport r = tms::time_scales_of(sim, T);
  CHECK(r.viscous_relaxation_green == tms_test::rel(2.695).epsilon(1e-3));  // from the contact's overlap
  CHECK(r.time_to_max_overlap == tms_test::rel(184).epsilon(0.005));
  CHECK(r.thermal_limit == 0.0);  // NoHeat: not given
  CHECK(r.time_step == 1e-3);
  tms::Simulation<B, Law> coarse(B{}, two_spheres(R, 0.0297 * R, T, T), Law::make(), {}, model_config(0.05));
  CHECK_THROWS_WITH_AS(tms::time_scales_of(coarse, T), doctest::Contains("elastic limit"), std::invalid_argument);
}

TEST_CASE_TEMPLATE("sintering: a free chain lags the quasi-static contraction by the mass scaling's inertia, as the "
                   "time-scale report's body inertia says", B, TMS_TEST_BACKENDS) {
  // Quasi-statically every contact of a free chain is a free pair, so the chain contracts by (n - 1) times a
  // pair's approach whatever its length. With inertia, the ends move first and the pull reaches the middle by
  // momentum diffusion through the dashpots, in a time ~ (n/2)^2 m*/c_n: a long chain lags where a short one
  // does not, and a smaller S_m removes the lag (docs/sintering.md, "Inertia").
  using namespace tms_test_sintering;
  const double T = 1350 + celsius, R = radius;
  const tms::TmsContact<>::Params law = tms::TmsContact<>::make();
  auto fraction = [&](std::size_t n, double mass_scale) {
    tms::TimeScaleInput in;
    in.radius = R;
    in.mass_scale = mass_scale;
    in.time_step = 1e-4;
    in.temperature = T;
    in.green_overlap = 0.0297 * R;
    in.body_half_extent = static_cast<double>(n) * R;  // half the chain: n/2 particle diameters
    return tms::time_scales(law, in);
  };
  // the paper's S_m: a pair follows (its lag m*/c_n = 2.7 s, above), a chain of 16 does not
  const tms::TimeScaleReport long_paper = fraction(16, 1.8e19), long_small = fraction(16, 1.8e16);
  CHECK(long_paper.body_inertial_fraction == tms_test::rel(64 * 2.695 / 184.0).epsilon(0.01));
  CHECK_FALSE(long_paper.body_inertia_negligible);
  CHECK(long_paper.body_mass_scale_limit == tms_test::rel(1.8e19 * 0.1 / long_paper.body_inertial_fraction).epsilon(1e-12));
  CHECK(long_small.body_inertia_negligible);
  CHECK(long_paper.text.find("body inertia") != std::string::npos);
  CHECK(long_paper.text.find("NOT negligible") != std::string::npos);

  const double t_end = 20.0;  // each contact from 0.030 R to 0.15 R quasi-statically
  const double pair = chain_contraction_ratio<B>(2, 1.8e19, 1e-3, t_end, T);
  const double mid_chain = chain_contraction_ratio<B>(8, 1.8e19, 1e-3, t_end, T);
  const double long_chain = chain_contraction_ratio<B>(16, 1.8e19, 1e-3, t_end, T);
  const double long_light = chain_contraction_ratio<B>(16, 1.8e16, 2e-4, t_end, T);
  INFO("contraction / quasi-static at 20 s: pair " << pair << ", 8 at S_m 1.8e19 " << mid_chain << ", 16 " << long_chain
                                                   << ", 16 at 1.8e16 " << long_light);
  CHECK(pair == tms_test::rel(1.0).epsilon(0.01));  // the pair's own lag of a few m*/c_n, early
  CHECK(mid_chain < pair);                           // the lag grows with the length
  CHECK(long_chain < mid_chain);
  CHECK(long_chain < 0.8);                           // the 16-chain at the paper's S_m lags by more than 20 %
  CHECK(long_light == tms_test::rel(1.0).epsilon(0.01));  // 1000x lighter: quasi-static again
  CHECK(long_light > long_chain + 0.25);
}
