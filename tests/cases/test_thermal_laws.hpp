// Thermal laws alone: material correlations, f_res, conduction, radiation, convection, the furnace
// program and the similarity factors (MODEL.md 4, 5, 7). Pure functions: plain TEST_CASEs.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <cmath>
#include <stdexcept>

#include "tms/thermal/conduction.hpp"
#include "tms/thermal/convection.hpp"
#include "tms/thermal/furnace.hpp"
#include "tms/thermal/properties.hpp"
#include "tms/thermal/radiation.hpp"
#include "tms/thermal/similarity.hpp"

namespace tms_test_thermal {

inline tms::ContactGeometry contact(double radius_i, double radius_j, double overlap, double T_i, double T_j,
                                    double kappa_i, double kappa_j) {
  tms::ContactGeometry g;
  g.radius_i = radius_i;
  g.radius_j = radius_j;
  g.effective_radius = radius_i * radius_j / (radius_i + radius_j);
  g.overlap = overlap;
  g.distance = radius_i + radius_j - overlap;
  g.normal = {1, 0, 0};
  g.temperature_i = T_i;
  g.temperature_j = T_j;
  g.conductivity_i = kappa_i;
  g.conductivity_j = kappa_j;
  return g;
}

}  // namespace tms_test_thermal

TEST_CASE("thermal: alumina correlations (1) and (2) at 25 °C give 767 J/(kg K) and 32.9 W/(m K)") {
  const tms::AluminaProperties::Params p{};
  const double T = 298.15;  // 25 °C
  // to the paper's digits
  CHECK(std::round(tms::AluminaProperties::heat_capacity(p, T)) == 767.0);
  CHECK(std::round(10.0 * tms::AluminaProperties::conductivity(p, T)) == 329.0);
  // the correlations' own values in °C, evaluated by hand: 1117 + 0.14*1000 - 411 exp(-6) at 1000 °C
  CHECK(tms::AluminaProperties::heat_capacity(p, 1273.15) ==
        tms_test::rel(1117.0 + 140.0 - 411.0 * std::exp(-6.0)).epsilon(1e-12));
  CHECK(tms::AluminaProperties::conductivity(p, 1273.15) ==
        tms_test::rel(5.85 + 15360.0 * std::exp(-2.0) / 1516.0).epsilon(1e-12));
  // alumina conducts worse and stores more heat when hot
  CHECK(tms::AluminaProperties::conductivity(p, 1623.15) < tms::AluminaProperties::conductivity(p, T));
  CHECK(tms::AluminaProperties::heat_capacity(p, 1623.15) > tms::AluminaProperties::heat_capacity(p, T));

  const tms::ConstantProperties::Params c{800.0, 20.0};
  CHECK(tms::ConstantProperties::heat_capacity(c, 1500.0) == 800.0);
  CHECK(tms::ConstantProperties::conductivity(c, 300.0) == 20.0);

  struct Broken { struct Params {}; static double heat_capacity(const Params&, double) { return 1; } };
  static_assert(!tms::MaterialProperties<Broken>, "a property policy without conductivity is rejected");
}

TEST_CASE("thermal: f_res (eq. 8) in its three regimes and at both boundaries") {
  const double R = 1e-7, f = 0.18, lo = 0.03, hi = 0.05;
  CHECK(tms::resistivity_factor(0.0, R, f, lo, hi) == f);
  CHECK(tms::resistivity_factor(0.01 * R, R, f, lo, hi) == f);                             // green necks
  CHECK(tms::resistivity_factor(lo * R, R, f, lo, hi) == tms_test::rel(f).epsilon(1e-12));  // lower boundary
  CHECK(tms::resistivity_factor(0.04 * R, R, f, lo, hi) == tms_test::rel(f + 0.5 * (1 - f)).epsilon(1e-12));
  CHECK(tms::resistivity_factor(0.035 * R, R, f, lo, hi) == tms_test::rel(f + 0.25 * (1 - f)).epsilon(1e-12));
  CHECK(tms::resistivity_factor(hi * R, R, f, lo, hi) == tms_test::rel(1.0).epsilon(1e-12));  // upper boundary
  CHECK(tms::resistivity_factor(0.3 * R, R, f, lo, hi) == 1.0);                             // wide necks
  // continuous at both boundaries
  const double eps = 1e-9;
  CHECK(tms::resistivity_factor((lo + eps) * R, R, f, lo, hi) == tms_test::rel(f).epsilon(1e-6));
  CHECK(tms::resistivity_factor((hi - eps) * R, R, f, lo, hi) == tms_test::rel(1.0).epsilon(1e-6));
  // lambda_min == lambda_max is a step, no division by zero
  CHECK(tms::resistivity_factor(0.029 * R, R, f, lo, lo) == f);
  CHECK(tms::resistivity_factor(0.031 * R, R, f, lo, lo) == 1.0);
}

TEST_CASE("thermal: conduction Q = 2 r_c S_l f_res kappa_ij (T_j - T_i) (eqs. 6-8)") {
  using tms_test_thermal::contact;
  tms::Conduction::Params p;  // f* = 0.18, lambda 0.03..0.05, L = R
  const double R = 1.015e-7, delta = 0.04 * R;
  SUBCASE("equal spheres in the transition regime") {
    const auto g = contact(R, R, delta, 300.0, 400.0, 30.0, 30.0);
    const double r_c = std::sqrt(2.0 * R * delta);  // eq. 7
    const double expected = 2.0 * r_c * 1.0 * (0.18 + 0.5 * 0.82) * 30.0 * 100.0;
    CHECK(tms::Conduction::heat_into_i(p, g) == tms_test::rel(expected).epsilon(1e-12));
    CHECK(tms::Conduction::conductance(p, g) * 100.0 == tms_test::rel(expected).epsilon(1e-12));
    // heat flows from hot to cold, and swapping the pair reverses it exactly
    const auto h = contact(R, R, delta, 400.0, 300.0, 30.0, 30.0);
    CHECK(tms::Conduction::heat_into_i(p, h) == -tms::Conduction::heat_into_i(p, g));
  }
  SUBCASE("similarity factor S_l multiplies, the normalising length 2R keeps f*") {
    const auto g = contact(R, R, delta, 300.0, 400.0, 30.0, 30.0);
    tms::Conduction::Params scaled = p;
    scaled.length_scaling = 1.21e-6;
    CHECK(tms::Conduction::heat_into_i(scaled, g) == tms_test::rel(1.21e-6 * tms::Conduction::heat_into_i(p, g)));
    tms::Conduction::Params musen = p;
    musen.normalising_length_factor = 2.0;  // delta / 2R = 0.02 < lambda_min
    CHECK(tms::Conduction::conductance(musen, g) ==
          tms_test::rel(2.0 * std::sqrt(2.0 * R * delta) * 0.18 * 30.0).epsilon(1e-12));
  }
  SUBCASE("unequal spheres and temperatures: R = 2R*, r_c = sqrt(4 R* delta), harmonic-type mean") {
    const double Ri = 1e-7, Rj = 3e-7, Rs = Ri * Rj / (Ri + Rj), d = 0.2 * 2 * Rs;
    const auto g = contact(Ri, Rj, d, 300.0, 310.0, 10.0, 30.0);
    CHECK(tms::Conduction::conductance(p, g) == tms_test::rel(2.0 * std::sqrt(4.0 * Rs * d) * 15.0).epsilon(1e-12));
  }
  SUBCASE("no contact, no conduction") {
    const auto g = contact(R, R, -1e-9, 300.0, 400.0, 30.0, 30.0);
    CHECK(tms::Conduction::heat_into_i(p, g) == 0.0);
  }
  CHECK(tms::contact_conductivity(0.0, 0.0) == 0.0);
  CHECK_NOTHROW(tms::validate(p));
  tms::Conduction::Params bad = p;
  bad.lambda_max = 0.01;
  CHECK_THROWS_AS(tms::validate(bad), std::invalid_argument);
  bad = p;
  bad.minimum_factor = 0;
  CHECK_THROWS_AS(tms::validate(bad), std::invalid_argument);
}

TEST_CASE("thermal: radiation (eqs. 3, 4) and convection (eq. 5) act on outer particles only") {
  tms::SurfaceContext c{1e-7, 500.0, 1500.0, tms::flag::outer};
  const double A = 3.14159265358979323846 * 1e-14;
  tms::Radiation::Params rad;  // eps 0.8, SI sigma
  rad.area_scaling = 1.1e-3;
  CHECK(tms::Radiation::heat(rad, c) ==
        tms_test::rel(0.8 * 5.670374419e-8 * 1.1e-3 * A * (std::pow(1500.0, 4) - std::pow(500.0, 4))).epsilon(1e-12));
  tms::Convection::Params conv;  // h_c = 5
  conv.area_scaling = 1.1e-3;
  CHECK(tms::Convection::heat(conv, c) == tms_test::rel(5.0 * 1.1e-3 * A * 1000.0).epsilon(1e-12));
  CHECK(tms::Convection::conductance(conv, c) == tms_test::rel(5.0 * 1.1e-3 * A).epsilon(1e-12));
  // d Q_rad / dT = -4 eps sigma S_a A T^3 is bounded by the conductance
  CHECK(tms::Radiation::conductance(rad, c) ==
        tms_test::rel(4.0 * 0.8 * 5.670374419e-8 * 1.1e-3 * A * std::pow(1500.0, 3)).epsilon(1e-12));
  // a hot particle in a cold furnace loses heat
  tms::SurfaceContext hot{1e-7, 1500.0, 500.0, tms::flag::outer};
  CHECK(tms::Radiation::heat(rad, hot) == tms_test::rel(-tms::Radiation::heat(rad, c)).epsilon(1e-12));
  CHECK(tms::Convection::heat(conv, hot) < 0);
  // inner particles: nothing
  tms::SurfaceContext inner{1e-7, 500.0, 1500.0, tms::flag::fixed};
  CHECK(tms::Radiation::heat(rad, inner) == 0.0);
  CHECK(tms::Convection::heat(conv, inner) == 0.0);
  CHECK(tms::Radiation::conductance(rad, inner) == 0.0);

  rad.emissivity = 1.5;
  CHECK_THROWS_AS(tms::validate(rad), std::invalid_argument);
  conv.heat_transfer_coefficient = -1;
  CHECK_THROWS_AS(tms::validate(conv), std::invalid_argument);
}

TEST_CASE("thermal: furnace program segments (MODEL.md 7)") {
  SUBCASE("instantaneous: T_env = T_hold from t = 0") {
    const auto f = tms::FurnaceProgram::instantaneous(1623.15);
    CHECK(f.temperature(-1.0) == 298.15);
    CHECK(f.temperature(0.0) == 1623.15);
    CHECK(f.temperature(1e-9) == 1623.15);
    CHECK(f.temperature(1200.0) == 1623.15);
  }
  SUBCASE("constant rate: T_env = min(T_0 + rate t, T_hold)") {
    const double rate = 250.0, hold = 1623.15;  // 250 °C/s to 1350 °C: 5.3 s
    const auto f = tms::FurnaceProgram::constant_rate(rate, hold, 1200.0);
    for (double t : {0.0, 1.0, 3.3, 5.29, 5.3, 6.0, 100.0, 1205.3, 5000.0})
      CHECK(f.temperature(t) == tms_test::rel(std::min(298.15 + rate * t, hold)).epsilon(1e-12));
    CHECK(f.end_time() == tms_test::rel(5.3 + 1200.0).epsilon(1e-12));
    const auto slow = tms::FurnaceProgram::constant_rate(10.0 / 60.0, hold);  // 10 °C/min: 7950 s
    CHECK(slow.end_time() == tms_test::rel(7950.0).epsilon(1e-12));
  }
  SUBCASE("heat, hold, cool, jump") {
    tms::FurnaceProgram f;  // 298.15 K
    f.heat_to(1298.15, 100.0).hold(60.0).cool_to(798.15, 10.0).jump_to(298.15);
    CHECK(f.temperature(5.0) == tms_test::rel(798.15));
    CHECK(f.temperature(10.0) == tms_test::rel(1298.15));
    CHECK(f.temperature(40.0) == tms_test::rel(1298.15));
    CHECK(f.temperature(70.0) == tms_test::rel(1298.15));
    CHECK(f.temperature(95.0) == tms_test::rel(1048.15));
    CHECK(f.temperature(119.999) == tms_test::rel(798.16).epsilon(1e-6));
    CHECK(f.end_time() == tms_test::rel(120.0));
    CHECK(f.temperature(f.end_time()) == 298.15);  // the jump counts at its time
    CHECK(f.temperature(1e6) == 298.15);
  }
  SUBCASE("validation names the parameter") {
    tms::FurnaceProgram f;
    CHECK_THROWS_AS(f.heat_to(200.0, 10.0), std::invalid_argument);   // not a heating segment
    CHECK_THROWS_AS(f.cool_to(400.0, 10.0), std::invalid_argument);   // not a cooling segment
    CHECK_THROWS_AS(f.heat_to(1000.0, 0.0), std::invalid_argument);   // no rate
    CHECK_THROWS_AS(f.hold(-1.0), std::invalid_argument);
    CHECK_THROWS_AS(f.jump_to(-5.0), std::invalid_argument);
    CHECK_THROWS_AS(tms::FurnaceProgram(0.0), std::invalid_argument);
    try {
      f.heat_to(1000.0, -2.0);
      FAIL("no exception");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find("rate") != std::string::npos);
      CHECK(std::string(e.what()).find("-2") != std::string::npos);
    }
  }
}

TEST_CASE("thermal: similarity factors S_a = d_num/d_exp, S_l = (d_num/d_exp)^2 (MODEL.md 5)") {
  const auto s = tms::ThermalSimilarity::from_diameters(22e-6, 20e-3);  // the paper's sample
  CHECK(s.area_scaling == tms_test::rel(1.1e-3).epsilon(1e-12));
  CHECK(s.length_scaling == tms_test::rel(1.21e-6).epsilon(1e-12));
  const auto g = tms::ThermalSimilarity::given(2e-3, 5e-6);
  CHECK(g.area_scaling == 2e-3);
  CHECK(g.length_scaling == 5e-6);
  CHECK(tms::ThermalSimilarity::none().length_scaling == 1.0);
  CHECK_THROWS_AS(tms::ThermalSimilarity::from_diameters(0.0, 20e-3), std::invalid_argument);
  CHECK_THROWS_AS(tms::ThermalSimilarity::from_diameters(22e-6, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(tms::ThermalSimilarity::given(1e-3, std::nan("")), std::invalid_argument);
}
