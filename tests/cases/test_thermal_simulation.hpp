// Heat through the Simulation, on the heat-only path (tms::NoForce + tms::Frozen: a static packing):
// closed forms for conduction, radiation and convection, conservation, the stability refusal and the
// similarity scaling (MODEL.md 4, 5). Fixed positions with chosen overlaps, so every conductance is
// known in closed form.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tms/contact/no_force.hpp"
#include "tms/core/integrator.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/simulation.hpp"
#include "tms/sample/outer_layer.hpp"
#include "tms/thermal/conduction.hpp"
#include "tms/thermal/convection.hpp"
#include "tms/thermal/furnace.hpp"
#include "tms/thermal/heat_model.hpp"
#include "tms/thermal/properties.hpp"
#include "tms/thermal/radiation.hpp"
#include "tms/thermal/similarity.hpp"

namespace tms_test_thermal {

constexpr double pi = 3.14159265358979323846;
constexpr double density = 3950.0, heat_capacity = 767.0, conductivity = 32.9;

inline double thermal_mass(double R) { return density * 4.0 / 3.0 * pi * R * R * R * heat_capacity; }  // C [J/K]

template <class B, class... M>
using HeatOnly = tms::Simulation<B, tms::NoForce, tms::Heat<tms::ConstantProperties, M...>, tms::Frozen>;

template <class... M>
typename tms::Heat<tms::ConstantProperties, M...>::Params heat_params() {
  typename tms::Heat<tms::ConstantProperties, M...>::Params h;
  h.properties = {heat_capacity, conductivity};
  return h;
}

inline tms::SimulationConfig config(double dt) {
  tms::SimulationConfig c;
  c.time_step = dt;
  c.density = density;
  return c;
}

// Closed-form conductance of a contact with f_res = 1 (overlap beyond lambda_max R) [W/K].
inline double conductance(double R_i, double R_j, double overlap, double S_l) {
  const double Rs = R_i * R_j / (R_i + R_j);
  return 2.0 * std::sqrt(4.0 * Rs * overlap) * S_l * conductivity;
}

// Simple cubic lattice (spacing a = 2R - overlap) cut to a cylinder with height = diameter = n a,
// axis z, lowest layer at z = a/2. Every contact has the same overlap.
inline tms::ParticleSet lattice_cylinder(int n, double R, double overlap, double T0) {
  const double a = 2.0 * R - overlap, half = 0.5 * n * a;
  tms::ParticleSet p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = (i + 0.5) * a - half, y = (j + 0.5) * a - half;
      if (x * x + y * y > (half - 0.5 * a) * (half - 0.5 * a) + 1e-6 * a * a) continue;
      for (int k = 0; k < n; ++k) p.add({x, y, (k + 0.5) * a}, R, {}, {}, T0);
    }
  return p;
}

}  // namespace tms_test_thermal

TEST_CASE_TEMPLATE("heat: two spheres in contact relax as exp(-H (1/C_1 + 1/C_2) t), mean conserved", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_thermal;
  B backend{};
  const double R1 = 1e-7, R2 = 1.5e-7, Rs = R1 * R2 / (R1 + R2), delta = 0.1 * 2 * Rs;  // f_res = 1
  const auto S = tms::ThermalSimilarity::from_diameters(22e-6, 20e-3);
  const double H = conductance(R1, R2, delta, S.length_scaling);
  const double C1 = thermal_mass(R1), C2 = thermal_mass(R2), lambda = H * (1 / C1 + 1 / C2);
  tms::ParticleSet p;
  p.add({0, 0, 0}, R1, {}, {}, 400.0);
  p.add({R1 + R2 - delta, 0, 0}, R2, {}, {}, 300.0);
  auto h = heat_params<tms::Conduction>();
  h.template mechanism<tms::Conduction>().length_scaling = S.length_scaling;
  const double dt = 0.01 / lambda;
  HeatOnly<B, tms::Conduction> sim(backend, p, {}, h, config(dt));
  CHECK(sim.max_stable_heat_step() == tms_test::rel(std::min(C1, C2) / H).epsilon(1e-12));

  const double mean0 = (C1 * 400.0 + C2 * 300.0) / (C1 + C2);
  const double content0 = sim.total_heat_content();
  CHECK(content0 == tms_test::rel(C1 * 400.0 + C2 * 300.0).epsilon(1e-12));
  for (int chunk = 1; chunk <= 4; ++chunk) {
    sim.run(50);
    const auto q = sim.particles();
    const double dT = q.temperature[0] - q.temperature[1], n = 50.0 * chunk;
    CHECK(dT == tms_test::rel(100.0 * std::pow(1.0 - lambda * dt, n)).epsilon(1e-10));  // explicit Euler, exactly
    CHECK(dT == tms_test::rel(100.0 * std::exp(-lambda * sim.time())).epsilon(0.012));  // the continuous law
    const double mean = (C1 * q.temperature[0] + C2 * q.temperature[1]) / (C1 + C2);
    CHECK(std::abs(mean - mean0) < 1e-12 * mean0);
    CHECK(std::abs(sim.total_heat_content() - content0) < 1e-13 * content0);
  }
}

TEST_CASE_TEMPLATE("heat: a chain of N spheres with insulated ends decays at (2H/C)(1 - cos(pi/N))", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_thermal;
  B backend{};
  const int N = 10;
  const double R = 1e-7, delta = 0.06 * R, S_l = 1e-6;
  const double H = conductance(R, R, delta, S_l), C = thermal_mass(R);
  const double lambda1 = 2.0 * H / C * (1.0 - std::cos(pi / N));
  tms::ParticleSet p;
  for (int i = 0; i < N; ++i) p.add({i * (2 * R - delta), 0, 0}, R, {}, {}, i < N / 2 ? 500.0 : 300.0);
  auto h = heat_params<tms::Conduction>();
  h.template mechanism<tms::Conduction>().length_scaling = S_l;
  const double dt = 0.05 * C / H;  // lambda_1 dt = 0.005
  HeatOnly<B, tms::Conduction> sim(backend, p, {}, h, config(dt));
  CHECK(sim.max_stable_heat_step() == tms_test::rel(C / (2 * H)).epsilon(1e-12));

  // after t = 2/lambda_1 the higher odd modes (lambda_3 = 8.4 lambda_1) are gone from T_0 - T_{N-1}
  const auto end_difference = [&sim]() {
    const auto q = sim.particles();
    return q.temperature.front() - q.temperature.back();
  };
  const std::size_t steps = static_cast<std::size_t>(std::ceil(1.0 / (lambda1 * dt)));
  sim.run(2 * steps);
  const double t1 = sim.time(), d1 = end_difference();
  sim.run(steps);
  const double t2 = sim.time(), d2 = end_difference();
  const double rate = std::log(d1 / d2) / (t2 - t1);
  CHECK(rate == tms_test::rel(-std::log(1.0 - lambda1 * dt) / dt).epsilon(1e-5));  // the discrete mode
  CHECK(rate == tms_test::rel(lambda1).epsilon(0.005));                           // the continuous one
  // the slowest mode's shape: cos(pi (i + 1/2) / N) about the mean
  const auto q = sim.particles();
  double mean = 0;
  for (double T : q.temperature) mean += T / N;
  CHECK(mean == tms_test::rel(400.0).epsilon(1e-13));
  for (int i = 0; i < N; ++i)
    CHECK((q.temperature[i] - mean) / (q.temperature[0] - mean) ==
          tms_test::rel(std::cos(pi * (i + 0.5) / N) / std::cos(pi * 0.5 / N)).epsilon(1e-4));
}

TEST_CASE_TEMPLATE("heat: conduction alone conserves the total heat to round-off on a random packing", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_thermal;
  B backend{};
  // a jittered lattice of spheres of random size and temperature: many contacts of random overlap,
  // in all three f_res regimes
  const double R = 1e-7;
  std::uint64_t seed = 2024;
  auto uniform = [&seed]() {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) * (1.0 / 9007199254740992.0);
  };
  tms::ParticleSet p;
  const double a = 1.94 * R;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 7; ++k) {
        const tms::Vec3 jitter{uniform() - 0.5, uniform() - 0.5, uniform() - 0.5};
        p.add(tms::Vec3{i * a, j * a, k * a} + 0.05 * R * jitter, R * (0.97 + 0.06 * uniform()), {}, {},
              300.0 + 1000.0 * uniform());
      }
  auto h = heat_params<tms::Conduction>();
  h.template mechanism<tms::Conduction>().length_scaling = 1.21e-6;
  const double dt = 0.5 * HeatOnly<B, tms::Conduction>(backend, p, {}, h, config(1e-12)).max_stable_heat_step();
  HeatOnly<B, tms::Conduction> sim(backend, p, {}, h, config(dt));
  std::size_t touching = 0;
  for (const auto& r : sim.contacts()) touching += r.overlap > 0;
  CHECK(touching > 2 * p.size());

  const double content0 = sim.total_heat_content();
  const auto T0 = sim.particles().temperature;
  sim.run(200);
  const auto q = sim.particles();
  CHECK(std::abs(sim.total_heat_content() - content0) < 1e-13 * content0);
  // heat did move, and no new extremes appeared (dt below the limit: a discrete maximum principle)
  double moved = 0;
  for (std::size_t i = 0; i < q.size(); ++i) moved = std::max(moved, std::abs(q.temperature[i] - T0[i]));
  CHECK(moved > 100.0);
  CHECK(*std::max_element(q.temperature.begin(), q.temperature.end()) <= *std::max_element(T0.begin(), T0.end()));
  CHECK(*std::min_element(q.temperature.begin(), q.temperature.end()) >= *std::min_element(T0.begin(), T0.end()));
}

TEST_CASE_TEMPLATE("heat: an outer sphere heated by radiation alone follows the closed-form time", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_thermal;
  B backend{};
  const double R = 1e-7, T_env = 1623.15, T0 = 298.15, S_a = 1.1e-3, eps = 0.8, sigma = 5.670374419e-8;
  const double C = thermal_mass(R), A = pi * R * R;
  // C dT/dt = eps sigma S_a A (T_e^4 - T^4) integrates to
  // t(T) = C / (4 eps sigma S_a A T_e^3) [ln((T_e + T)/(T_e - T)) + 2 atan(T/T_e)], taken between T_0 and T
  const auto t_of = [&](double T) {
    return C / (4 * eps * sigma * S_a * A * T_env * T_env * T_env) *
           (std::log((T_env + T) / (T_env - T)) + 2 * std::atan(T / T_env));
  };
  tms::ParticleSet p;
  p.add({0, 0, 0}, R, {}, {}, T0, tms::flag::outer);
  p.add({10 * R, 0, 0}, R, {}, {}, T0);  // inner: radiation does not reach it
  auto h = heat_params<tms::Radiation>();
  h.template mechanism<tms::Radiation>().area_scaling = S_a;
  const double t90 = t_of(0.9 * T_env) - t_of(T0);
  HeatOnly<B, tms::Radiation> sim(backend, p, {}, h, config(t90 / 2000));
  sim.set_environment_temperature(T_env);
  for (int chunk = 0; chunk < 4; ++chunk) {
    sim.run(500);
    const auto q = sim.particles();
    CHECK(q.temperature[1] == T0);
    CHECK(t_of(q.temperature[0]) - t_of(T0) == tms_test::rel(sim.time()).epsilon(2e-3));
  }
  CHECK(sim.particles().temperature[0] == tms_test::rel(0.9 * T_env).epsilon(2e-3));
}

TEST_CASE_TEMPLATE("heat: convection alone is exponential, and follows a furnace ramp", B, TMS_TEST_BACKENDS) {
  using namespace tms_test_thermal;
  B backend{};
  const double R = 1e-7, T0 = 298.15, S_a = 1.1e-3, h_c = 5.0;
  const double C = thermal_mass(R), k = h_c * S_a * pi * R * R / C;  // 1/tau [1/s]
  tms::ParticleSet p;
  p.add({0, 0, 0}, R, {}, {}, T0, tms::flag::outer);
  auto h = heat_params<tms::Convection>();
  h.template mechanism<tms::Convection>().area_scaling = S_a;
  const double dt = 0.002 / k;
  SUBCASE("instantaneous furnace: T_env - T = (T_env - T_0) exp(-t / tau)") {
    const double T_env = 1323.15;
    HeatOnly<B, tms::Convection> sim(backend, p, {}, h, config(dt));
    sim.set_environment_temperature(T_env);
    for (int chunk = 1; chunk <= 3; ++chunk) {
      sim.run(400);
      const double T = sim.particles().temperature[0];
      CHECK(T_env - T == tms_test::rel((T_env - T0) * std::pow(1 - k * dt, 400.0 * chunk)).epsilon(1e-10));
      CHECK(T_env - T == tms_test::rel((T_env - T0) * std::exp(-k * sim.time())).epsilon(0.003));
    }
  }
  SUBCASE("ramp at beta: T = T_0 + beta t - beta tau (1 - exp(-t / tau)), from a FurnaceProgram") {
    const double tau = 1 / k, beta = 1000.0 / (4 * tau);  // reaches the hold after 4 tau
    const auto furnace = tms::FurnaceProgram::constant_rate(beta, T0 + 1000.0);
    HeatOnly<B, tms::Convection> sim(backend, p, {}, h, config(dt));
    sim.set_environment([furnace](double t) { return furnace.temperature(t); });
    sim.run(1000);  // t = 2 tau, still ramping
    const double t = sim.time(), T = sim.particles().temperature[0];
    CHECK(sim.environment_temperature() == tms_test::rel(furnace.temperature(t - dt)));
    CHECK(T == tms_test::rel(T0 + beta * t - beta * tau * (1 - std::exp(-t / tau))).epsilon(1e-3));
    CHECK(furnace.temperature(t) - T == tms_test::rel(beta * tau * (1 - std::exp(-t / tau))).epsilon(0.01));
  }
}

TEST_CASE_TEMPLATE("heat: the stability check refuses a too-large step and names the largest stable one", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_thermal;
  B backend{};
  const double R = 1e-7, delta = 0.02 * R, S_l = 1.21e-6;  // green neck: f_res = f*
  const double H = 2.0 * std::sqrt(2.0 * R * delta) * S_l * 0.18 * conductivity, C = thermal_mass(R);
  tms::ParticleSet p;
  for (int i = 0; i < 3; ++i) p.add({i * (2 * R - delta), 0, 0}, R, {}, {}, i == 1 ? 1000.0 : 300.0);
  auto h = heat_params<tms::Conduction>();
  h.template mechanism<tms::Conduction>().length_scaling = S_l;
  const double limit = C / (2 * H);  // the middle sphere has two contacts
  {
    HeatOnly<B, tms::Conduction> sim(backend, p, {}, h, config(0.5 * limit));
    CHECK(sim.max_stable_heat_step() == tms_test::rel(limit).epsilon(1e-12));
  }
  CHECK_THROWS_AS((HeatOnly<B, tms::Conduction>(backend, p, {}, h, config(1.01 * limit))), tms::InstabilityError);
  try {
    HeatOnly<B, tms::Conduction> sim(backend, p, {}, h, config(3 * limit));
    FAIL("a too-large heat step was accepted");
  } catch (const tms::InstabilityError& e) {
    const std::string what = e.what();
    CHECK(what.find("heat") != std::string::npos);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", limit);  // the largest stable step, in seconds
    CHECK(what.find(std::string(buf).substr(0, 3)) != std::string::npos);
  }
  // just below the limit the explicit update stays bounded (no new extremes), above it (check off) it
  // overshoots: what the refusal prevents
  {
    HeatOnly<B, tms::Conduction> sim(backend, p, {}, h, config(0.99 * limit));
    sim.run(50);
    for (double T : sim.particles().temperature) CHECK((T >= 300.0 && T <= 1000.0));
  }
  {
    tms::SimulationConfig c = config(1.5 * limit);
    c.check_heat_stability = false;
    HeatOnly<B, tms::Conduction> sim(backend, p, {}, h, c);
    sim.run(20);
    const auto T = sim.particles().temperature;
    CHECK(std::abs(T[1] - T[0]) > 700.0);  // the oscillation grows: |1 - 3 H dt / C| = 1.25 per step
  }
}

TEST_CASE_TEMPLATE("heat: similarity scaling, two cylinders of different size follow one centre curve", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_thermal;
  B backend{};
  // Two lattice cylinders (height = diameter, 16 and 20 particles across) stand for the same 5 mm
  // sample, each with its own S_a = d_num / d_exp and S_l = (d_num / d_exp)^2. Furnace instantaneous at
  // 1050 °C, radiation + convection on the paper's outer layer, green necks (f_res = f*): Biot number
  // about 0.4, so both the surface and the conduction shape the curve. The curves differ by the outer
  // layer's share of the radius (MODEL.md 5), 16 % and 13 % here: about 2 % in temperature. A wrong
  // S_l (linear in d_num, say) would put them 9 % apart.
  const double R = 1e-7, delta = 0.02 * R, T0 = 298.15, T_env = 1323.15, d_exp = 5e-3;
  const double a = 2 * R - delta, t_end = 12.0;
  const int samples = 6;
  const auto run = [&](int n) {
    auto p = lattice_cylinder(n, R, delta, T0);
    const tms::Cylinder cyl{{0, 0, 0.5 * n * a}, 0.5 * n * a, n * a};
    tms::mark_outer_layer(p, cyl, R);
    const auto S = tms::ThermalSimilarity::from_diameters(n * a, d_exp);
    using Sim = HeatOnly<B, tms::Conduction, tms::Radiation, tms::Convection>;
    auto h = heat_params<tms::Conduction, tms::Radiation, tms::Convection>();
    h.template mechanism<tms::Conduction>().length_scaling = S.length_scaling;
    h.template mechanism<tms::Radiation>().area_scaling = S.area_scaling;
    h.template mechanism<tms::Convection>().area_scaling = S.area_scaling;
    const double limit = Sim(backend, p, {}, h, config(1e-9)).max_stable_heat_step();
    const int steps_per_sample = static_cast<int>(std::ceil(t_end / samples / (0.95 * limit)));
    Sim sim(backend, p, {}, h, config(t_end / samples / steps_per_sample));
    sim.set_environment_temperature(T_env);
    std::vector<std::size_t> centre;  // the 8 particles around the cylinder's centre
    for (std::size_t i = 0; i < p.size(); ++i)
      if (tms::norm(p.position[i] - cyl.centre) < a) centre.push_back(i);
    REQUIRE(centre.size() == 8);
    std::vector<double> curve;  // (T_centre - T_0) / (T_env - T_0) at t_end * s / samples
    for (int s = 1; s <= samples; ++s) {
      sim.run(steps_per_sample);
      const auto q = sim.particles();
      double T = 0;
      for (std::size_t i : centre) T += q.temperature[i] / centre.size();
      curve.push_back((T - T0) / (T_env - T0));
    }
    CHECK(sim.time() == tms_test::rel(t_end).epsilon(1e-9));
    return curve;
  };
  const std::vector<double> small = run(16), large = run(20);
  for (int s = 0; s < samples; ++s) {
    CAPTURE(s);
    INFO("t = " << t_end * (s + 1) / samples << " s: centre " << small[s] << " (16 across), " << large[s]
                   << " (20 across)");
    CHECK(std::abs(small[s] - large[s]) < 0.03);
  }
  CHECK(large[1] < 0.4);     // a real lag at first (t = 4 s)
  CHECK(large.back() > 0.85);  // and the centre has heated
}
