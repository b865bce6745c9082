// Walls on every backend: the particle-impact benchmarks of Chung & Ooi (2011), "Benchmark tests for
// verifying discrete element modelling codes at particle impact level", Granular Matter 13:643-656,
// against their closed forms:
//   test 2  normal impact of an aluminium alloy and a magnesium alloy sphere on a rigid plane: maximum
//           overlap, peak force and contact duration of Hertz (within 1 %);
//   test 3  normal impact with restitution coefficients 0.2 .. 1 (aluminium oxide, cast iron): the
//           rebound speed over the impact speed is e (within 1 %);
//   tests 4-6  oblique impacts (a constant speed at incident angles; a constant normal velocity with
//           tangential velocities; a constant normal velocity with spins): in the sliding regime
//           (psi = v_c / (mu (1 + e) v_n) > 7/2, v_c the contact point's tangential speed) the
//           rigid-body impulse theory is exact: dV_t = -mu (1 + e) v_n, R dw = 5/2 mu (1 + e) v_n (the
//           tangential restitution and the spin after impact, within 1 %); in the sticking regime
//           (psi < 7/2) the contact stops sliding, the tangential impulse stays below the Coulomb
//           bound and the angular momentum about the contact point, I w + m R V_t, is conserved
//           (within 0.5 %: the lever arm is R - delta).
// The materials are the benchmark's (its tests' tables, as the benchmark's public implementations in
// Yade and PySPH give them): aluminium alloy E = 70 GPa, nu = 0.30 (test 2; 0.33 in tests 4-6),
// rho = 2699 kg/m^3 (test 2; 2700 in 4-6); magnesium alloy 40 GPa, 0.35, 1800; aluminium oxide
// 380 GPa, 0.23, 4000; cast iron 100 GPa, 0.25, 7000; steel 208 GPa, 0.30, 7850; polyethylene 1 GPa,
// 0.40, 1400. The plane is rigid (E = infinity: E* = E / (1 - nu^2)).
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>

#include "support/approx.hpp"

namespace tms_test_walls {

struct Material {
  double youngs_modulus, poisson_ratio, density;
};

// A sphere of material `mat` against a rigid plane z = 0 (wall material 1): the law table and a run.
template <class B>
using PlaneSim = tms::Simulation<B, tms::HertzMindlin, tms::Materials<2>, tms::Walls<tms::Plane>>;

inline tms::PairTable<tms::HertzMindlin::Params, 2> rigid_plane_laws(const Material& mat, double restitution,
                                                                      double friction) {
  return tms::PairTable<tms::HertzMindlin::Params, 2>::mixed([&](int, int b) {
    const double E_b = b == 1 ? HUGE_VAL : mat.youngs_modulus;  // material 1: the rigid plane
    return tms::HertzMindlin::make(mat.youngs_modulus, mat.poisson_ratio, E_b, mat.poisson_ratio, restitution, friction);
  });
}

// The Hertz impact of a sphere (radius R, mass m) on a rigid plane at speed v: maximum overlap, peak
// force and duration (t_c = (4/5) B(2/5, 1/2) d_max / v).
struct HertzImpact {
  double overlap, force, duration;
};
inline HertzImpact hertz_on_plane(const Material& mat, double R, double v) {
  const double m = mat.density * 4.0 / 3.0 * std::numbers::pi * R * R * R;
  const double Es = mat.youngs_modulus / (1 - mat.poisson_ratio * mat.poisson_ratio);
  const double d = std::pow(15.0 * m * v * v / (16.0 * Es * std::sqrt(R)), 0.4);
  return {d, 4.0 / 3.0 * Es * std::sqrt(R) * std::pow(d, 1.5),
          0.8 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) * d / v};
}

// One sphere fired at the plane z = 0 with velocity (vt, 0, -vn) and spin (0, w, 0), from just above it;
// the run until it has left, with dt = t_c / 2000.
template <class B>
PlaneSim<B> fire_at_plane(const Material& mat, double R, double vt, double vn, double w, double restitution,
                          double friction) {
  tms::ParticleSet ps;
  const HertzImpact h = hertz_on_plane(mat, R, vn);
  ps.add({0, 0, R + 0.01 * h.overlap}, R, {vt, 0, -vn}, {0, w, 0});
  typename PlaneSim<B>::wall_set_type walls;
  walls.add(tms::Plane{.point = {0, 0, 0}, .normal = {0, 0, 1}}, tms::WallMotion::fixed(), /*material=*/1);
  tms::SimulationConfig cfg;
  cfg.material_densities = {mat.density, mat.density};
  cfg.time_step = h.duration / 2000;
  return PlaneSim<B>(B{}, ps, rigid_plane_laws(mat, restitution, friction), {}, cfg, walls);
}

// An oblique impact's outcome against the rigid-body theory (Chung & Ooi tests 4-6).
struct Oblique {
  double psi;              // v_c / (mu J), J = v_n + v_n' the normal impulse per mass
  double tangential;       // dV_t / (mu J): -1 sliding throughout
  double spin;             // R dw / (mu J): 5/2 sliding throughout
  double momentum_before;  // I w + m R V_t about the contact point
  double momentum_after;
  double tangential_velocity, spin_after;  // V_t' [m/s], w' [rad/s]
  double overlap_ratio;                    // Hertz's d_max / R: how far the lever arm R - delta is from R
};
template <class B>
Oblique oblique_impact(const Material& mat, double R, double vt, double vn, double w, double restitution,
                       double friction) {
  auto sim = fire_at_plane<B>(mat, R, vt, vn, w, restitution, friction);
  sim.run(6000);
  CHECK(sim.walls().report(0).contacts == 0);  // it has left
  const auto p = sim.particles();
  const double m = mat.density * 4.0 / 3.0 * std::numbers::pi * R * R * R, I = 0.4 * m * R * R;
  const double J = vn + p.velocity[0].z;
  const double vc = vt - R * w;  // contact point velocity along x: V + w x (-R z)
  const double s = vc > 0 ? 1.0 : -1.0;
  return {std::fabs(vc) / (friction * J), s * (p.velocity[0].x - vt) / (friction * J),
          s * R * (p.angular_velocity[0].y - w) / (friction * J), I * w + m * R * vt,
          I * p.angular_velocity[0].y + m * R * p.velocity[0].x, p.velocity[0].x, p.angular_velocity[0].y,
          hertz_on_plane(mat, R, vn).overlap / R};
}

// The two regimes' closed forms (see the header). The rigid-body theory's lever arm is R, the
// contact's R - delta (the contact point lies on the wall): the spin and the angular momentum about
// the contact point differ from it by up to d_max / R (2.7 % for polyethylene in test 5, below 0.6 %
// for the others), which the tolerances add.
inline void check_regime(const Oblique& o) {
  CAPTURE(o.psi);
  CAPTURE(o.overlap_ratio);
  if (o.psi > 3.5 * 1.2) {  // sliding throughout
    CHECK(o.tangential == tms_test::rel(-1.0).epsilon(0.01));
    CHECK(o.spin == tms_test::rel(2.5).epsilon(0.01 + o.overlap_ratio));
  } else if (o.psi < 3.5 * 0.6) {  // sticks: the impulse stays below the Coulomb bound
    CHECK(o.tangential > -0.95);
    CHECK(o.tangential < 0.0);
  }
  CHECK(o.momentum_after == tms_test::rel(o.momentum_before).epsilon(0.005 + o.overlap_ratio));
}

}  // namespace tms_test_walls

TEST_CASE_TEMPLATE("Walls, Chung & Ooi test 2: a sphere's normal impact on a rigid plane matches Hertz (overlap, force, "
                   "duration)", B, TMS_TEST_BACKENDS) {
  using namespace tms_test_walls;
  const double R = 0.1, v = 0.2;
  for (const Material mat : {Material{7.0e10, 0.30, 2699}, Material{4.0e10, 0.35, 1800}}) {  // Al alloy, Mg alloy
    CAPTURE(mat.youngs_modulus);
    const HertzImpact h = hertz_on_plane(mat, R, v);
    auto sim = fire_at_plane<B>(mat, R, 0, v, 0, 1.0, 0.0);
    double overlap = 0, force = 0, duration = 0, wall_force = 0;
    for (int k = 0; k < 3000; ++k) {
      sim.step();
      const auto x = tms::to_host(sim.backend(), sim.arrays().position);
      const auto f = tms::to_host(sim.backend(), sim.arrays().force);
      overlap = std::max(overlap, R - x[0].z);
      if (f[0].z > force) {
        force = f[0].z;
        wall_force = -sim.walls().report(0).force.z;  // the plane receives the opposite
      }
      if (f[0].z > 0) duration += sim.time_step();
    }
    CHECK(overlap == tms_test::rel(h.overlap).epsilon(0.01));
    CHECK(force == tms_test::rel(h.force).epsilon(0.01));
    CHECK(duration == tms_test::rel(h.duration).epsilon(0.01));
    CHECK(wall_force == tms_test::rel(force).epsilon(1e-12));
    CHECK(sim.particles().velocity[0].z == tms_test::rel(v).epsilon(0.005));  // elastic: the speed returns
  }
}

TEST_CASE_TEMPLATE("Walls, Chung & Ooi test 3: the coefficient of restitution against a plane is reproduced", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_walls;
  const double R = 2.5e-3, v = 3.9;
  for (const Material mat : {Material{3.8e11, 0.23, 4000}, Material{1.0e11, 0.25, 7000}}) {  // Al oxide, cast iron
    for (double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      CAPTURE(mat.youngs_modulus);
      CAPTURE(e);
      auto sim = fire_at_plane<B>(mat, R, 0, v, 0, e, 0.0);
      sim.run(6000);
      CHECK(sim.walls().report(0).contacts == 0);
      CHECK(sim.particles().velocity[0].z / v == tms_test::rel(e).epsilon(0.01));
    }
  }
}

TEST_CASE_TEMPLATE("Walls, Chung & Ooi test 4: oblique impacts at incident angles, sliding and sticking regimes", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_walls;
  const double R = 2.5e-3, v = 3.9, mu = 0.092, e = 0.98;  // aluminium oxide; tan(theta*) = 7/2 mu (1 + e): 32.5 deg
  for (double degrees : {5.0, 10.0, 20.0, 45.0, 60.0, 80.0}) {
    CAPTURE(degrees);
    const double a = degrees * std::numbers::pi / 180;
    const Oblique o = oblique_impact<B>(Material{3.8e11, 0.23, 4000}, R, v * std::sin(a), v * std::cos(a), 0, e, mu);
    check_regime(o);
    if (degrees >= 45) {  // the tangential restitution V_t'/V_t and the spin after impact: the sliding closed forms
      CHECK(o.tangential_velocity / (v * std::sin(a)) == tms_test::rel(1 - mu * (1 + e) / std::tan(a)).epsilon(0.01));
      CHECK(o.spin_after * R / (v * std::cos(a)) == tms_test::rel(2.5 * mu * (1 + e)).epsilon(0.01));
    }
  }
}

TEST_CASE_TEMPLATE("Walls, Chung & Ooi test 5: oblique impacts with a constant normal velocity, sliding and sticking "
                   "regimes", B, TMS_TEST_BACKENDS) {
  using namespace tms_test_walls;
  const double R = 1e-5, vn = 5.0, mu = 0.3;  // steel and polyethylene, e = 1: psi* = 7
  for (const Material mat : {Material{2.08e11, 0.30, 7850}, Material{1.0e9, 0.40, 1400}}) {
    for (double vt : {1.0, 3.0, 15.0, 30.0}) {
      CAPTURE(mat.youngs_modulus);
      CAPTURE(vt);
      check_regime(oblique_impact<B>(mat, R, vt, vn, 0, 1.0, mu));
    }
  }
}

TEST_CASE_TEMPLATE("Walls, Chung & Ooi test 6: spinning spheres with a constant normal velocity, sliding and sticking "
                   "regimes", B, TMS_TEST_BACKENDS) {
  using namespace tms_test_walls;
  const double R = 0.1, vn = 0.2, mu = 0.4;  // aluminium alloy, e = 1: psi* = 7, at w = 5.6 rad/s
  for (double w : {0.5, 2.0, 10.0, 21.0}) {
    CAPTURE(w);
    const Oblique o = oblique_impact<B>(Material{7.0e10, 0.33, 2700}, R, 0, vn, w, 1.0, mu);
    check_regime(o);
  }
}
