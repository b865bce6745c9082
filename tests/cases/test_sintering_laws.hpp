// Sintering laws alone (MODEL.md 3, 3.2, 3.3): Delta_b, the Parhami-McMeeking forces, repulsion about
// delta_max, the regime selector (eq. 12), the TMS composition and its state changes, the time-scale
// report. Pure functions: plain TEST_CASEs.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tms/contact/hertz_mindlin.hpp"
#include "tms/contact/regime.hpp"
#include "tms/contact/repulsion.hpp"
#include "tms/contact/sintering.hpp"
#include "tms/contact/timescales.hpp"
#include "tms/contact/tms_law.hpp"

namespace tms_test_sintering {

inline constexpr double radius = 1.015e-7;           // paper's particle radius [m] (diameter 0.203 um)
inline constexpr double celsius = 273.15;
inline constexpr double pair_mass = 155.7135267;     // m* = S_m rho 4/3 pi R^3 / 2 with S_m = 1.8e19 [kg]

// A pair seen by a contact law: radii, overlap, temperatures, relative velocity (translational and at
// the contact point equal), n along x.
inline tms::ContactGeometry pair(double R_i, double R_j, double overlap, double T_i, double T_j,
                                 tms::Vec3 relative_velocity = {}, double dt = 1e-3) {
  tms::ContactGeometry g;
  g.normal = {1, 0, 0};
  g.radius_i = R_i;
  g.radius_j = R_j;
  g.overlap = overlap;
  g.distance = R_i + R_j - overlap;
  g.effective_radius = R_i * R_j / (R_i + R_j);
  g.effective_mass = pair_mass;
  g.relative_velocity = relative_velocity;
  g.contact_velocity = relative_velocity;
  g.temperature_i = T_i;
  g.temperature_j = T_j;
  g.dt = dt;
  return g;
}

// Two laws whose states differ: not the elastic law, just something to compose with.
struct StickyElastic {  // an elastic law with its own relax(): sets a marker the test can see
  struct Params {
    double stiffness = 1.0;
  };
  struct State {
    double rest_overlap = 0;
    int relaxed = 0;
  };
  static TMS_HD tms::ContactForce eval(const Params& p, const tms::ContactGeometry& g, State& s) {
    tms::ContactForce f;
    f.force = p.stiffness * (g.overlap - s.rest_overlap) * g.normal;
    return f;
  }
  static TMS_HD State initial_state(const Params&, const tms::ContactGeometry& g, bool at_start) {
    return {at_start ? g.overlap : 0.0, 0};
  }
  static TMS_HD void relax(const Params&, const tms::ContactGeometry& g, State& s) {
    s.rest_overlap = g.overlap;
    ++s.relaxed;
  }
};
struct ConstantPull {  // a replacement sintering law: constant attraction, no viscosity
  struct Params {
    double pull = 2.0;
  };
  static TMS_HD tms::ContactForce eval(const Params& p, const tms::ContactGeometry& g) {
    tms::ContactForce f;
    f.force = -p.pull * g.normal;
    return f;
  }
};
struct NotASinteringLaw {
  struct Params {};
  static double eval(const Params&, const tms::ContactGeometry&) { return 0; }
};

}  // namespace tms_test_sintering

TEST_CASE("sintering: Delta_b (eq. 19) equals MODEL.md's 2.69e-34 at 1250 C and 2.55e-33 at 1350 C") {
  using tms::ParhamiMcMeeking;
  const ParhamiMcMeeking::Params p{};
  const double d1250 = ParhamiMcMeeking::diffusion_parameter(p, 1250 + tms_test_sintering::celsius);
  const double d1350 = ParhamiMcMeeking::diffusion_parameter(p, 1350 + tms_test_sintering::celsius);
  CHECK(d1250 == tms_test::rel(2.69e-34).epsilon(2e-3));  // MODEL.md's three digits
  CHECK(d1350 == tms_test::rel(2.55e-33).epsilon(2e-3));
  // the formula itself, with k_B and R_g written out
  const double T = 1623.15;
  CHECK(d1350 == tms_test::rel(8.47e-30 * 1.3e-8 * std::exp(-4.75e5 / (8.314462618 * T)) / (1.380649e-23 * T))
                     .epsilon(1e-13));
  // Arrhenius: 100 K hotter is ~9.5x faster here; far below T_min it underflows to the floor, not 0
  CHECK(d1350 / d1250 == tms_test::rel(9.461).epsilon(1e-3));
  CHECK(ParhamiMcMeeking::diffusion_parameter(p, 300.0) > 0.0);
  // the inverse that the viscosities use: 1 / Delta_b to round-off, finite where Delta_b hits its floor
  for (const double t : {300.0, 1373.15, 1523.15, 1623.15, 2000.0})
    CHECK(ParhamiMcMeeking::inverse_diffusion_parameter(p, t) * ParhamiMcMeeking::diffusion_parameter(p, t) ==
          tms_test::rel(1.0).epsilon(1e-14));
  const double cold = ParhamiMcMeeking::inverse_diffusion_parameter(p, 20.0);
  CHECK(std::isfinite(cold));
  CHECK(cold * ParhamiMcMeeking::diffusion_parameter(p, 20.0) == tms_test::rel(1.0).epsilon(1e-14));
}

TEST_CASE("sintering: forces of eqs. 21-22 in the sign convention of MODEL.md 2") {
  using tms::ParhamiMcMeeking;
  using namespace tms_test_sintering;
  const ParhamiMcMeeking::Params p{};
  const double T = 1350 + celsius, R = radius, delta = 0.0297 * R;
  const double D = ParhamiMcMeeking::diffusion_parameter(p, T);
  const tms::ContactForce f = ParhamiMcMeeking::eval(p, pair(R, R, delta, T, T, {-1e-9, 2e-9, 0}));
  // equal spheres: R = 2R* = R_i, r_c^2 = 2 R delta; attraction (9/8) pi R gamma_s along -n
  const double attraction = 9.0 / 8.0 * std::numbers::pi * R * 1.1;
  CHECK(f.force.x == tms_test::rel(-attraction).epsilon(1e-14));
  CHECK(f.force.y == 0.0);
  CHECK(f.tangential.x == 0.0);  // no torque
  const double rc2 = 2.0 * R * delta;
  CHECK(f.normal_damping == tms_test::rel(std::numbers::pi * rc2 * rc2 / (8.0 * D)).epsilon(1e-13));
  CHECK(f.tangential_damping == tms_test::rel(0.01 * std::numbers::pi * R * R * rc2 / (8.0 * D)).epsilon(1e-13));
  // MODEL.md 3.2: about 2.7 s of m*/c_n on a green neck at 1350 C
  CHECK(pair_mass / f.normal_damping == tms_test::rel(2.69).epsilon(5e-3));
  // at rest the pair approaches at v_n = -attraction / c_n, the quasi-static rate alpha gamma Delta/(2 R delta^2)
  CHECK(attraction / f.normal_damping ==
        tms_test::rel(ParhamiMcMeeking::free_pair_approach_rate(p, R, delta, T)).epsilon(1e-13));
  // unequal spheres: R = 2 R*, r_c^2 = 4 R* delta
  const double Ri = R, Rj = 2 * R, Rs = Ri * Rj / (Ri + Rj);
  const tms::ContactForce u = ParhamiMcMeeking::eval(p, pair(Ri, Rj, delta, T - 20, T + 20));
  CHECK(u.force.x == tms_test::rel(-9.0 / 8.0 * std::numbers::pi * 2 * Rs * 1.1).epsilon(1e-14));
  CHECK(u.normal_damping == tms_test::rel(std::numbers::pi * std::pow(4 * Rs * delta, 2) / (8.0 * D)).epsilon(1e-3));
  // nothing at or beyond separation
  const tms::ContactForce none = ParhamiMcMeeking::eval(p, pair(R, R, -1e-10, T, T));
  CHECK(none.force.x == 0.0);
  CHECK(none.normal_damping == 0.0);
}

TEST_CASE("sintering: repulsion about delta_max = (0.8 R)^2 / (4 R*) (eqs. 17-18, MODEL.md 3.3)") {
  using tms::HertzRepulsion;
  using namespace tms_test_sintering;
  const tms::HertzMindlin::Params hm = tms::HertzMindlin::make(3.8e11, 0.23, 0.1);
  const HertzRepulsion::Params p = HertzRepulsion::make(hm);
  const double R = radius, T = 1623.15;
  CHECK(HertzRepulsion::max_overlap(p, pair(R, R, 0.1 * R, T, T)) == tms_test::rel(0.32 * R).epsilon(1e-14));
  CHECK(HertzRepulsion::max_overlap(p, pair(R, 3 * R, 0.1 * R, T, T)) == tms_test::rel(0.64 * 0.75 * R).epsilon(1e-14));
  // at delta_max the neck is r_c/R = 0.8
  const tms::ContactGeometry at_max = pair(R, R, 0.32 * R, T, T);
  CHECK(at_max.neck_radius() / at_max.pair_radius() == tms_test::rel(0.8).epsilon(1e-14));
  CHECK(HertzRepulsion::eval(p, at_max).force.x == 0.0);
  CHECK(HertzRepulsion::eval(p, pair(R, R, 0.2 * R, T, T, {-1, 0, 0})).force.x == 0.0);
  // beyond: 2/3 S_n (delta - delta_max), S_n = 2 E* sqrt(R* delta), damping as A.3 on v_n
  const double delta = 0.33 * R, vn = -1e-9;
  const double Sn = 2.0 * hm.effective_youngs_modulus * std::sqrt(0.5 * R * delta);
  const tms::ContactForce f = HertzRepulsion::eval(p, pair(R, R, delta, T, T, {vn, 0, 0}));
  CHECK(f.force.x ==
        tms_test::rel(2.0 / 3.0 * Sn * 0.01 * R - hm.damping_factor * std::sqrt(Sn * pair_mass) * vn).epsilon(1e-13));
  CHECK(f.normal_damping == 0.0);
  CHECK(f.tangential.x == 0.0);
  // the plain-Hertz option takes S_n from delta - delta_max
  HertzRepulsion::Params q = p;
  q.stiffness_from_whole_overlap = false;
  const double Sq = 2.0 * hm.effective_youngs_modulus * std::sqrt(0.5 * R * 0.01 * R);
  CHECK(HertzRepulsion::eval(q, pair(R, R, delta, T, T)).force.x == tms_test::rel(2.0 / 3.0 * Sq * 0.01 * R).epsilon(1e-13));
  // the stop criterion is a parameter (MUSEN today: 0.746)
  q.max_neck_ratio = 0.746;
  CHECK(HertzRepulsion::max_overlap(q, at_max) == tms_test::rel(0.746 * 0.746 * 0.5 * R).epsilon(1e-14));
  q.max_neck_ratio = 0;
  CHECK_THROWS_WITH_AS(tms::validate(q), doctest::Contains("max_neck_ratio"), std::invalid_argument);
}

TEST_CASE("sintering: the selector follows eq. 12 as MODEL.md 3's table") {
  using tms::Regime;
  using tms::TemperatureSelector;
  using namespace tms_test_sintering;
  const TemperatureSelector::Params p{};
  CHECK(p.minimum_temperature == 1373.15);
  const double R = radius, dmax = 0.32 * R, Tmin = 1373.15;
  auto sel = [&](double delta, double Ti, double Tj) { return TemperatureSelector::select(p, pair(R, R, delta, Ti, Tj), dmax); };
  CHECK(sel(0.03 * R, Tmin - 1e-9, Tmin - 1e-9) == Regime::elastic);
  CHECK(sel(0.03 * R, Tmin, Tmin) == Regime::sintering);               // T_bar >= T_min
  CHECK(sel(0.03 * R, Tmin - 50, Tmin + 50) == Regime::sintering);     // the mean decides, not either particle
  CHECK(sel(0.03 * R, Tmin - 50, Tmin + 49.9) == Regime::elastic);
  CHECK(sel(dmax * (1 - 1e-12), 1623.15, 1623.15) == Regime::sintering);
  CHECK(sel(dmax, 1623.15, 1623.15) == Regime::sintering_repulsion);  // delta >= delta_max
  CHECK(sel(0.5 * R, 1000, 1000) == Regime::elastic);                  // cold: elastic whatever the overlap
}

TEST_CASE("sintering: below T_min the TMS law is Hertz-Mindlin, step for step") {
  using namespace tms_test_sintering;
  using Tms = tms::TmsContact<>;
  const Tms::Params p = Tms::make();
  const double R = radius, T = 1000 + celsius;
  tms::ContactGeometry g = pair(R, R, 0.02 * R, T, T);
  Tms::State s = Tms::initial_state(p, g, true);
  tms::HertzMindlin::State h = tms::HertzMindlin::initial_state(p.elastic, g, true);
  for (int k = 0; k < 50; ++k) {  // loading and sliding: spring, damping and the Coulomb limit
    g.overlap = (0.02 + 0.001 * k) * R;
    g.relative_velocity = g.contact_velocity = {-1e-7, 3e-6 * std::sin(0.3 * k), 1e-6};
    const tms::ContactForce a = Tms::eval(p, g, s), b = tms::HertzMindlin::eval(p.elastic, g, h);
    REQUIRE(s.regime == tms::Regime::elastic);
    CHECK(a.force == b.force);
    CHECK(a.tangential == b.tangential);
    CHECK(a.normal_damping == 0.0);
    CHECK(s.elastic.plastic_overlap == h.plastic_overlap);
    CHECK(s.elastic.tangential_spring == h.tangential_spring);
  }
}

TEST_CASE("sintering: state changes of MODEL.md 3.2 (relax on entering, track, Hertz-Mindlin about the sintered state)") {
  using namespace tms_test_sintering;
  using Tms = tms::TmsContact<>;
  const Tms::Params p = Tms::make();
  const double R = radius, cold = 1373.15 - 1.0, hot = 1373.15 + 1.0;
  // a cold contact loaded and sheared: elastic overlap and a tangential spring
  tms::ContactGeometry g = pair(R, R, 0.05 * R, cold, cold, {0, 1e-6, 0});
  Tms::State s = Tms::initial_state(p, g, false);
  g.overlap = 0.06 * R;
  Tms::eval(p, g, s);
  REQUIRE(s.regime == tms::Regime::elastic);
  REQUIRE(s.elastic.plastic_overlap == 0.0);
  REQUIRE(tms::norm(s.elastic.tangential_spring) > 0.0);
  // heated: the stresses relax, delta_pl := delta, spring reset; the force is the sintering one
  g.temperature_i = g.temperature_j = hot;
  const tms::ContactForce f = Tms::eval(p, g, s);
  CHECK(s.regime == tms::Regime::sintering);
  CHECK(s.elastic.plastic_overlap == g.overlap);
  CHECK(tms::norm(s.elastic.tangential_spring) == 0.0);
  const tms::ContactForce pm = tms::ParhamiMcMeeking::eval(p.sintering, g);
  CHECK(f.force == pm.force);
  CHECK(f.normal_damping == pm.normal_damping);
  CHECK(f.tangential_damping == pm.tangential_damping);
  // delta_pl tracks delta while sintering
  g.overlap = 0.1 * R;
  Tms::eval(p, g, s);
  CHECK(s.elastic.plastic_overlap == 0.1 * R);
  // cooled again: Hertz-Mindlin about the sintered state, F_n = 2/3 S_n (delta - delta_pl)
  g.temperature_i = g.temperature_j = cold;
  g.relative_velocity = g.contact_velocity = {};
  g.overlap = 0.1 * R;
  const tms::ContactForce unloaded = Tms::eval(p, g, s);
  CHECK(s.regime == tms::Regime::elastic);
  CHECK(unloaded.force.x == 0.0);  // stress-free at the sintered overlap
  g.overlap = 0.101 * R;
  const tms::ContactForce loaded = Tms::eval(p, g, s);
  const double Sn = 2.0 * p.elastic.effective_youngs_modulus * std::sqrt(0.5 * R * g.overlap);
  CHECK(loaded.force.x == tms_test::rel(2.0 / 3.0 * Sn * 0.001 * R).epsilon(1e-12));
  CHECK(s.elastic.plastic_overlap == 0.1 * R);
}

TEST_CASE("sintering: beyond delta_max the sintering force keeps acting and the repulsion adds on top (MODEL.md 3.3)") {
  using namespace tms_test_sintering;
  using Tms = tms::TmsContact<>;
  const Tms::Params p = Tms::make();
  const double R = radius, T = 1623.15;
  tms::ContactGeometry g = pair(R, R, 0.33 * R, T, T, {-1e-10, 0, 0});
  Tms::State s = Tms::initial_state(p, g, true);
  const tms::ContactForce f = Tms::eval(p, g, s);
  CHECK(s.regime == tms::Regime::sintering_repulsion);
  const tms::ContactForce a = tms::ParhamiMcMeeking::eval(p.sintering, g), b = tms::HertzRepulsion::eval(p.repulsion, g);
  CHECK(f.force.x == tms_test::rel(a.force.x + b.force.x).epsilon(1e-14));
  CHECK(f.normal_damping == a.normal_damping);
  CHECK(f.tangential_damping == a.tangential_damping);
  // the force is continuous across delta_max: no on/off jump
  const double dmax = 0.32 * R;
  g.relative_velocity = {};
  g.overlap = dmax * (1 - 1e-9);
  const double below = Tms::eval(p, g, s).force.x;
  g.overlap = dmax * (1 + 1e-9);
  const double above = Tms::eval(p, g, s).force.x;
  CHECK(std::fabs(above - below) < 1e-6 * std::fabs(below));
  // the two balance at delta_max + x, x from 2/3 S_n(delta) x = (9/8) pi R gamma_s
  const double attraction = 9.0 / 8.0 * std::numbers::pi * R * 1.1;
  double x = 0;
  for (int k = 0; k < 50; ++k)
    x = attraction / (2.0 / 3.0 * 2.0 * p.elastic.effective_youngs_modulus * std::sqrt(0.5 * R * (dmax + x)));
  g.overlap = dmax + x;
  CHECK(std::fabs(Tms::eval(p, g, s).force.x) < 1e-9 * attraction);
  CHECK(x / R == tms_test::rel(3.58e-4).epsilon(5e-3));
}

TEST_CASE("sintering: the TMS law is composed of replaceable policies") {
  using namespace tms_test_sintering;
  static_assert(tms::ContactLaw<tms::TmsContact<>>);
  static_assert(tms::ContactLaw<tms::ParhamiMcMeeking> && tms::ContactLaw<tms::HertzRepulsion>);
  static_assert(tms::StatelessContactLaw<tms::ParhamiMcMeeking> && tms::RepulsionLaw<tms::HertzRepulsion>);
  static_assert(tms::RegimeSelector<tms::TemperatureSelector>);
  static_assert(!tms::StatelessContactLaw<NotASinteringLaw>, "eval must return a ContactForce");
  static_assert(!tms::RepulsionLaw<tms::ParhamiMcMeeking>, "a repulsion law says where it starts");
  static_assert(!tms::RegimeSelector<tms::HertzMindlin>);
  static_assert(tms::has_implicit_damping<tms::TmsContact<>>() && tms::has_implicit_damping<tms::ParhamiMcMeeking>());
  static_assert(!tms::has_implicit_damping<tms::HertzMindlin>());

  // replace the elastic law (with its own relax) and the sintering law, keep repulsion and selector
  using Custom = tms::TmsContact<StickyElastic, ConstantPull>;
  static_assert(tms::ContactLaw<Custom>);
  Custom::Params p;
  p.repulsion = tms::HertzRepulsion::make(tms::HertzMindlin::make(3.8e11, 0.23, 0.1));
  p.elastic.stiffness = 5.0;
  const double R = radius;
  tms::ContactGeometry g = pair(R, R, 0.1 * R, 1300, 1300);
  Custom::State s = Custom::initial_state(p, g, false);
  CHECK(Custom::eval(p, g, s).force.x == tms_test::rel(5.0 * 0.1 * R));  // cold: StickyElastic
  CHECK(s.elastic.relaxed == 0);
  g.temperature_i = g.temperature_j = 1400;
  CHECK(Custom::eval(p, g, s).force.x == -2.0);  // hot: ConstantPull, elastic relaxed by its own relax()
  CHECK(s.elastic.relaxed == 1);
  CHECK(s.elastic.rest_overlap == 0.1 * R);
  g.overlap = 0.4 * R;  // beyond delta_max: the stock repulsion on top
  const double rep = tms::HertzRepulsion::eval(p.repulsion, g).force.x;
  CHECK(rep > 0.0);
  CHECK(Custom::eval(p, g, s).force.x == tms_test::rel(-2.0 + rep));
}

TEST_CASE("sintering: time-scale report (MODEL.md 3.2 numbers) and refusal of unstable steps") {
  using namespace tms_test_sintering;
  const tms::TmsContact<>::Params law = tms::TmsContact<>::make();
  tms::TimeScaleInput in;
  in.radius = radius;
  in.mass_scale = 1.8e19;
  in.time_step = 1e-3;
  in.temperature = 1350 + celsius;
  in.green_overlap = 0.0297 * radius;
  in.thermal_limit = 6e-3;
  const tms::TimeScaleReport r = tms::time_scales(law, in);
  CHECK(r.effective_mass == tms_test::rel(pair_mass).epsilon(1e-9));
  CHECK(r.viscous_relaxation_green == tms_test::rel(2.7).epsilon(0.01));                  // "about 2.7 s"
  CHECK(r.viscous_relaxation_max_neck == tms_test::rel(23e-3).epsilon(0.01));            // paper: 23 ms
  CHECK(r.viscous_relaxation_minimum_temperature == tms_test::rel(4.5e-5).epsilon(0.01)); // at 1100 C
  CHECK(r.time_to_max_overlap == tms_test::rel(184).epsilon(0.005));                     // "about 184 s"
  CHECK(r.henrich_mass_scale_limit == tms_test::rel(8e15).epsilon(0.03));                // "about 8e15"
  CHECK_FALSE(r.henrich_satisfied);
  CHECK(r.inertia_negligible);  // a lag of 2.7 s in 184 s
  const double Sn = 2.0 * law.elastic.effective_youngs_modulus * std::sqrt(0.5 * radius * 0.32 * radius);
  CHECK(r.contact_period == tms_test::rel(std::numbers::pi * std::sqrt(r.effective_mass / Sn)).epsilon(1e-12));
  CHECK(r.elastic_step_limit > 10 * in.time_step);
  for (const char* key : {"Hertz contact period", "viscous relaxation", "thermal limit", "time step", "inertia", "Henrich"})
    CHECK(r.text.find(key) != std::string::npos);
  in.temperature = 1250 + celsius;
  CHECK(tms::time_scales(law, in).time_to_max_overlap == tms_test::rel(1740).epsilon(0.005));  // "1740 s"
  CHECK(tms::time_scales(law, in).viscous_relaxation_max_neck == tms_test::rel(2.5e-3).epsilon(0.03));

  // refusals name the limit and carry the report
  tms::TimeScaleInput bad = in;
  bad.time_step = 0.05;
  CHECK_THROWS_WITH_AS(tms::time_scales(law, bad), doctest::Contains("elastic limit"), std::invalid_argument);
  bad = in;
  bad.time_step = 7e-3;
  CHECK_THROWS_WITH_AS(tms::time_scales(law, bad), doctest::Contains("thermal limit 0.006"), std::invalid_argument);
  bad = in;
  bad.implicit_viscosity = false;  // 1e-3 s against m*/c_n = 4.5e-5 s at T_min: explicit diverges
  CHECK_THROWS_WITH_AS(tms::time_scales(law, bad), doctest::Contains("explicit viscous limit"), std::invalid_argument);
  bad = in;
  bad.green_overlap = 0;
  CHECK_THROWS_WITH_AS(tms::time_scales(law, bad), doctest::Contains("green_overlap"), std::invalid_argument);

  // A resumed run whose largest contact is at delta_max (0.32 R for r_c/R = 0.8): no time left to it, said so
  // (the 2026-12-13 paper-size resume printed a negative time and a negative lag).
  in.temperature = 1350 + celsius;
  CHECK_FALSE(r.at_max_overlap);
  in.green_overlap = 0.3243 * radius;
  const tms::TimeScaleReport resumed = tms::time_scales(law, in);
  CHECK(resumed.at_max_overlap);
  CHECK(resumed.time_to_max_overlap == 0.0);
  CHECK(resumed.inertial_lag_fraction == 0.0);
  CHECK(resumed.text.find("at delta_max already") != std::string::npos);
  CHECK(resumed.text.find("from delta_0 to delta_max") == std::string::npos);  // no time (once negative) printed
  in.green_overlap = 0.31 * radius;  // just below: a short, positive time
  const tms::TimeScaleReport near = tms::time_scales(law, in);
  CHECK_FALSE(near.at_max_overlap);
  CHECK(near.time_to_max_overlap > 0.0);
  CHECK(near.time_to_max_overlap < 0.1 * r.time_to_max_overlap);
}
