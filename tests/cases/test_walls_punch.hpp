// Walls on every backend: a pressure-controlled punch (tms/walls/motion.hpp) compacts a packed bed in
// a frictionless die on a floor and holds its target: its load settles at P A (within 1 %), the floor
// carries the same load (static equilibrium with a frictionless die: the die takes no axial force) and
// the punch comes to rest; a new target is followed. A massless punch too fast for its contacts'
// stiffness chatters and stops the run with the remedies.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include <tms/backend/openmp.hpp>
#include <tms/core/guard.hpp>
#include <tms/tms.hpp>

#include "support/approx.hpp"

namespace tms_test_walls {

template <class B>
using PunchSim = tms::Simulation<B, tms::HertzMindlin, tms::Materials<2>, tms::Walls<tms::Plane, tms::Disc, tms::CylinderWall>>;

// About 160 loose spheres (E = 100 MPa, e = 0.2, mu = 0.3 between them) in a die of radius 6 R on a floor
// (walls 0 and 1: steel, frictionless) under a disc punch (wall 2) that is to hold P = 20 kPa.
template <class B>
PunchSim<B> punch_on_bed(double approach_speed, double mass) {
  const double R = 1e-4, a = 6 * R, H = 12 * R;
  tms::PackingSpec spec;
  spec.container = tms::Container::cylinder(a, H);
  spec.radius = R;
  spec.packing_fraction = 0.5;
  spec.radius_scale = 1.0;
  spec.seed = 3;
  typename PunchSim<B>::wall_set_type walls;
  walls.add(tms::Plane{{0, 0, 0}, {0, 0, 1}}, {}, 1);
  walls.add(tms::CylinderWall{{0, 0, 0}, {0, 0, 1}, a}, {}, 1);
  walls.add(tms::Disc{{0, 0, H}, {0, 0, -1}, a},
            tms::WallMotion::pressure_controlled({.pressure = 2e4, .approach_speed = approach_speed, .mass = mass}), 1);
  const auto laws = tms::PairTable<tms::HertzMindlin::Params, 2>::mixed([](int, int b) {
    return b == 1 ? tms::HertzMindlin::make(1e8, 0.3, 2e11, 0.3, 0.2, 0.0) : tms::HertzMindlin::make(1e8, 0.3, 0.2, 0.3);
  });
  tms::SimulationConfig cfg;
  cfg.material_densities = {2500, 7800};
  cfg.time_step = 2e-7;
  return PunchSim<B>(B{}, tms::generate_packing(tms::OpenMP{}, spec), laws, {}, cfg, walls);
}

}  // namespace tms_test_walls

TEST_CASE_TEMPLATE("Walls: a punch holds its target pressure on a packed bed", B, TMS_TEST_BACKENDS) {
  const double R = 1e-4, a = 6 * R, P = 2e4, A = std::numbers::pi * a * a;
  const int floor = 0, die = 1, punch = 2;
  // A punch of 1e-6 kg (a hundred spheres'): stable at this step (tms/walls/motion.hpp), at rest in about 30 periods.
  auto sim = tms_test_walls::punch_on_bed<B>(0.5, 1e-6);
  auto settle_and_check = [&](double target) {
    sim.run(8000);
    double mean = 0, worst = 0;
    const int window = 1000;
    for (int k = 0; k < window; ++k) {
      sim.step();
      const double load = sim.walls().motion(punch).load;
      mean += load / window;
      worst = std::max(worst, std::abs(load - target * A));
    }
    const tms::WallReport top = sim.walls().report(punch), bottom = sim.walls().report(floor), side = sim.walls().report(die);
    CHECK(mean == tms_test::rel(target * A).epsilon(0.01));
    CHECK(worst < 0.03 * target * A);
    CHECK(top.pressure == tms_test::rel(target).epsilon(0.03));
    CHECK(top.target_pressure == target);
    CHECK(bottom.load == tms_test::rel(target * A).epsilon(0.03));  // the floor carries the punch's load
    CHECK(std::abs(side.force.z) < 1e-9 * target * A);              // a frictionless die takes no axial force
    CHECK(std::abs(sim.walls().motion(punch).speed) < 1e-3 * 0.5);  // the punch has come to rest
    CHECK(top.travel > 0);
    CHECK(top.travel == tms_test::rel(-top.displacement.z).epsilon(1e-12));
    CHECK(top.contacts > 10);
  };
  settle_and_check(P);
  const double travel = sim.walls().report(punch).travel;
  sim.walls().set_pressure(punch, 2 * P);  // a new target: the punch presses further and holds it
  settle_and_check(2 * P);
  CHECK(sim.walls().report(punch).travel > travel);
}

TEST_CASE_TEMPLATE("Walls: a massless punch too fast for its contacts chatters and stops the run with the remedies", B,
                   TMS_TEST_BACKENDS) {
  auto sim = tms_test_walls::punch_on_bed<B>(0.5, 0.0);  // K dt v_0 > 2 P A at the top layer's stiffness
  std::string message;
  try {
    sim.run(20000);
  } catch (const tms::InstabilityError& e) {
    message = e.what();
  }
  CHECK(message.find("wall 2 (disc) chatters") != std::string::npos);
  CHECK(message.find("Lower approach_speed below") != std::string::npos);
  CHECK(message.find("give the punch a mass of at least") != std::string::npos);
}
