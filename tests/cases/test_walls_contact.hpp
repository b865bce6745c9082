// Walls on every backend, beside the impact benchmarks: spheres resting under gravity on each wall
// shape settle at the static Hertz overlap (3 m g / (4 E* sqrt(R)))^(2/3) with the wall carrying m g;
// heat flows to an isothermal wall through one contact at the conductance 2 r_c S_l f_res kappa_iw
// (r_c = sqrt(4 R delta), f_res normalised by 2 R*= 2 R) and not to an adiabatic one; the nearest
// points of the shapes; runs with walls are bit-identical across schedules, thread counts and a
// resume from a checkpoint (in memory and from a file), and agree with the OpenMP backend; a particle
// sinters to a hot substrate at the closed-form rate of a sphere on a plane, or does not where the
// scenario lets it only slide; bad walls are refused with the key and the range.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/io/checkpoint.hpp>
#include <tms/io/wall_vtk.hpp>
#include <tms/tms.hpp>

#include "cases/test_core_mechanics.hpp"  // tms_test::bitwise_equal, lattice_cloud
#include "support/approx.hpp"

namespace tms_test_walls {

inline double sphere_mass(double rho, double R) { return rho * 4.0 / 3.0 * std::numbers::pi * R * R * R; }

using AllShapes = tms::Walls<tms::Plane, tms::Disc, tms::Rectangle, tms::CylinderWall>;

}  // namespace tms_test_walls

TEST_CASE("Walls: the nearest surface point of each shape (face, rim, edge, corner, inside and outside a cylinder)") {
  using tms::Vec3;
  auto near = [](const tms::WallSurface& s, const Vec3& dir, double d) {
    CHECK(s.distance == tms_test::rel(d).epsilon(1e-14));
    CHECK(tms::norm(s.direction - dir) < 1e-14);
  };
  const tms::Plane plane{{0, 0, 1}, {0, 0, 1}};
  near(tms::Plane::nearest(plane, {5, -3, 3}), {0, 0, -1}, 2);
  CHECK(tms::Plane::nearest(plane, {0, 0, 0.5}).distance == -0.5);  // behind the plane: a half-space
  const tms::Disc disc{{0, 0, 0}, {0, 0, 1}, 1.0};
  near(tms::Disc::nearest(disc, {0.5, 0, 2}), {0, 0, -1}, 2);     // over the face
  near(tms::Disc::nearest(disc, {0.5, 0, -2}), {0, 0, 1}, 2);     // under it: a thin sheet
  near(tms::Disc::nearest(disc, {4, 0, 4}), {-0.6, 0, -0.8}, 5);  // the rim, at (1, 0, 0)
  tms::Rectangle rect{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 4.0, 2.0};
  tms::Rectangle::prepare(rect, "test");
  near(tms::Rectangle::nearest(rect, {1.5, 0.5, 1}), {0, 0, -1}, 1);       // face
  near(tms::Rectangle::nearest(rect, {0, 4, 0}), {0, -1, 0}, 3);           // edge y = 1
  near(tms::Rectangle::nearest(rect, {3, 2, 0}), {-std::sqrt(0.5), -std::sqrt(0.5), 0}, std::sqrt(2.0));  // corner
  const tms::CylinderWall die{{0, 0, 0}, {0, 0, 1}, 2.0, 0.0, tms::CylinderWall::inside};
  near(tms::CylinderWall::nearest(die, {0.5, 0, 7}), {1, 0, 0}, 1.5);
  CHECK(tms::CylinderWall::nearest(die, {3, 0, 0}).distance == -1.0);  // outside a die: pushed back in
  const tms::CylinderWall pin{{0, 0, 0}, {0, 0, 1}, 2.0, 5.0, tms::CylinderWall::outside};
  near(tms::CylinderWall::nearest(pin, {0, 3, 1}), {0, -1, 0}, 1.0);
  CHECK(tms::CylinderWall::nearest(pin, {0, 3, 6}).distance == HUGE_VAL);  // beyond its end: no contact
}

TEST_CASE_TEMPLATE("Walls: spheres resting under gravity on every shape settle at the static Hertz overlap", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_walls;
  const double E = 1e7, nu = 0.25, rho = 1000, R = 0.01, g = 9.81;
  const double m = sphere_mass(rho, R), Es = E / (1 - nu * nu);  // a rigid wall
  const double d_s = std::pow(3 * m * g / (4 * Es * std::sqrt(R)), 2.0 / 3.0);
  using Sim = tms::Simulation<B, tms::HertzMindlin, tms::Materials<2>, AllShapes>;
  typename Sim::wall_set_type walls;
  // Each sphere touches one wall, 10 R from the others: a disc's face, a rectangle's face, the top of
  // a rod (a cylinder from outside), the bottom of a pipe (from inside); the plane lies far below.
  walls.add(tms::Plane{{0, 0, -1}, {0, 0, 1}}, {}, 1);
  walls.add(tms::Disc{{0, 0, 0}, {0, 0, 1}, 3 * R}, {}, 1);
  walls.add(tms::Rectangle{{10 * R, 0, 0}, {0, 0, 1}, {1, 1, 0}, 4 * R, 3 * R}, {}, 1);
  walls.add(tms::CylinderWall{{18 * R, -2 * R, -2 * R}, {0, 1, 0}, 2 * R, 4 * R, tms::CylinderWall::outside}, {}, 1);
  // (a cylinder is a half-space: the pipe, 6 R long, holds its sphere; the others lie beyond its ends)
  walls.add(tms::CylinderWall{{30 * R, 27 * R, 3 * R}, {0, 1, 0}, 3 * R, 6 * R, tms::CylinderWall::inside}, {}, 1);
  tms::ParticleSet ps;
  for (double x : {0.0, 10.0, 18.0}) ps.add({x * R, 0, R}, R);  // each just touching its wall
  ps.add({30 * R, 30 * R, R}, R);
  const auto laws = tms::PairTable<tms::HertzMindlin::Params, 2>::mixed(
      [&](int, int b) { return tms::HertzMindlin::make(E, nu, b == 1 ? HUGE_VAL : E, nu, 0.1, 0.5); });
  tms::SimulationConfig cfg;
  cfg.material_densities = {rho, rho};
  cfg.gravity = {0, 0, -g};
  const double period = 2 * std::numbers::pi / std::sqrt(2 * Es * std::sqrt(R * d_s) / m);  // small oscillations
  cfg.time_step = period / 100;
  Sim sim(B{}, ps, laws, {}, cfg, walls);
  sim.run(5000);
  const auto p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    CAPTURE(i);
    CHECK(R - p.position[i].z == tms_test::rel(d_s).epsilon(1e-6));
    CHECK(tms::norm(p.position[i] - ps.position[i] + tms::Vec3{0, 0, d_s}) < 1e-6 * d_s);  // no tangential drift
    const tms::WallReport r = sim.walls().report(static_cast<int>(i) + 1);
    CHECK(r.contacts == 1);
    CHECK(r.force.z == tms_test::rel(-m * g).epsilon(1e-6));  // the wall carries the sphere's weight
  }
  CHECK(sim.walls().report(0).contacts == 0);
  CHECK(sim.walls().report(0).force == tms::Vec3{});
  CHECK(sim.walls().report(1).load == tms_test::rel(m * g).epsilon(1e-6));  // a flat wall's load along its normal
  CHECK(sim.walls().report(1).pressure == tms_test::rel(m * g / (std::numbers::pi * 9 * R * R)).epsilon(1e-6));
}

TEST_CASE_TEMPLATE("Walls: heat flows to an isothermal wall through one contact at the conductance formula", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_walls;
  using Heat = tms::Heat<tms::ConstantProperties, tms::Conduction>;
  using Sim = tms::Simulation<B, tms::NoForce, tms::Frozen, Heat, tms::Walls<tms::Plane>>;
  const double R = 1e-4, rho = 3950, T0 = 300, Tw = 1000, kappa_w = 10.0;
  const double delta = 0.08 * R;  // delta / (2 R) = 0.04: halfway up the resistivity ramp, f_res = 0.59
  tms::ParticleSet ps;
  ps.add({0, 0, R - delta}, R, {}, {}, T0);               // on the isothermal floor
  ps.add({10 * R, 0, 4 * R + 0.5 * delta}, R, {}, {}, T0);  // against the adiabatic lid (at 5 R)
  Heat::Params heat;
  heat.mechanism<tms::Conduction>().length_scaling = 0.5;  // S_l
  const double cp = heat.properties.heat_capacity, kappa = heat.properties.conductivity;
  const double C = sphere_mass(rho, R) * cp;
  const double f_res = 0.18 + 0.82 * (0.04 - 0.03) / (0.05 - 0.03);
  const double G = 2 * std::sqrt(4 * R * delta) * 0.5 * f_res * (2 * kappa * kappa_w / (kappa + kappa_w));
  typename Sim::wall_set_type walls;
  walls.add(tms::Plane{{0, 0, 0}, {0, 0, 1}}, {}, 0, tms::WallThermal::isothermal(Tw, kappa_w));
  walls.add(tms::Plane{{0, 0, 5 * R}, {0, 0, -1}}, {}, 0, tms::WallThermal::adiabatic());
  tms::SimulationConfig cfg;
  cfg.density = rho;
  cfg.time_step = 1e-3 * C / G;
  Sim sim(B{}, ps, {}, heat, cfg, walls);
  CHECK(sim.max_stable_heat_step() == tms_test::rel(C / G).epsilon(1e-12));  // the wall's conductance binds
  const int n = 2000;
  sim.run(n - 1);
  const double before = sim.particles().temperature[0];
  sim.step();
  const auto p = sim.particles();
  // Explicit Euler: T_n - T_w = (T_0 - T_w) (1 - dt G / C)^n, exactly; the continuous exp within O(dt).
  CHECK(p.temperature[0] - Tw == tms_test::rel((T0 - Tw) * std::pow(1 - 1e-3, n)).epsilon(1e-10));
  CHECK(p.temperature[0] - Tw == tms_test::rel((T0 - Tw) * std::exp(-1e-3 * n)).epsilon(2e-3));
  const tms::WallReport hot = sim.walls().report(0), lid = sim.walls().report(1);
  CHECK(hot.heat_flow == tms_test::rel(-G * (Tw - before)).epsilon(1e-12));  // the wall gives what the particle takes
  CHECK(hot.heat_flow == tms_test::rel(-C * (p.temperature[0] - before) / cfg.time_step).epsilon(1e-8));
  CHECK(lid.heat_flow == 0.0);
  CHECK(p.temperature[1] == T0);  // an adiabatic wall exchanges nothing
}

namespace tms_test_walls {

// A jittered lattice of spinning spheres thrown about in a die (a cylinder) on a floor, under a
// pressure-controlled disc punch and beside a rectangle moving at a prescribed velocity.
template <class B, class Schedule = tms::default_schedule_t<B>>
using DieSim = tms::Simulation<B, tms::HertzMindlin, tms::Materials<2>, AllShapes, Schedule>;

// Its walls: 0 the floor, 1 the die, 2 the punch (on the highest sphere), 3 the moving plate.
inline tms::WallSet<tms::Plane, tms::Disc, tms::Rectangle, tms::CylinderWall> die_walls(const tms::ParticleSet& ps, double R) {
  double top = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) top = std::max(top, ps.position[i].z + ps.radius[i]);
  tms::WallSet<tms::Plane, tms::Disc, tms::Rectangle, tms::CylinderWall> walls;
  const tms::Vec3 axis_point{7.5 * R, 7.5 * R, -1.5 * R};
  walls.add(tms::Plane{axis_point, {0, 0, 1}}, {}, 1);
  walls.add(tms::CylinderWall{axis_point, {0, 0, 1}, 11 * R}, {}, 1);
  walls.add(tms::Disc{{7.5 * R, 7.5 * R, top - 0.1 * R}, {0, 0, -1}, 11 * R},
            tms::WallMotion::pressure_controlled({.pressure = 2e4, .approach_speed = 0.5}), 1);
  walls.add(tms::Rectangle{{7.5 * R, -1.5 * R, 8 * R}, {0, 1, 0}, {1, 0, 0}, 8 * R, 8 * R},
            tms::WallMotion::moving({0, 0.3, 0}), 1);
  return walls;
}

template <class B, class Schedule = tms::default_schedule_t<B>>
DieSim<B, Schedule> die_run(const B& backend, const tms::ParticleSet& ps, double R) {
  const auto laws = tms::PairTable<tms::HertzMindlin::Params, 2>::mixed(
      [](int, int b) { return tms::HertzMindlin::make(1e8, 0.3, b == 1 ? 2e11 : 1e8, 0.3, 0.5, 0.4); });
  tms::SimulationConfig cfg;
  cfg.material_densities = {2500, 7800};
  cfg.time_step = 2e-7;
  cfg.gravity = {0, 0, -2e3};
  return DieSim<B, Schedule>(backend, ps, laws, {}, cfg, die_walls(ps, R));
}

}  // namespace tms_test_walls

TEST_CASE_TEMPLATE("Walls: runs are bit-identical across schedules, thread counts and resumes, and agree with OpenMP",
                   B, TMS_TEST_BACKENDS) {
  using namespace tms_test_walls;
  const double R = 1e-4;
  const auto ps = tms_test::lattice_cloud(216, R, 5);
  auto gather = die_run<B, tms::GatherSchedule>(B{}, ps, R);
  auto fused = die_run<B, tms::FusedSchedule>(B{}, ps, R);
  std::size_t punch_contacts = 0, die_contacts = 0;
  for (int k = 0; k < 12; ++k) {
    gather.run(50);
    punch_contacts = std::max(punch_contacts, gather.walls().report(2).contacts);
    die_contacts = std::max(die_contacts, gather.walls().report(1).contacts);
  }
  fused.run(600);
  CHECK(punch_contacts > 0);  // the punch and the die are reached
  CHECK(die_contacts > 0);
  CHECK(tms_test::bitwise_equal(gather.particles().position, fused.particles().position));
  CHECK(gather.walls().motion(2).travel == fused.walls().motion(2).travel);
  if constexpr (requires(B b) { b.threads; }) {
    B one{};
    one.threads = 1;
    auto single = die_run<B, tms::GatherSchedule>(one, ps, R);
    single.run(600);
    CHECK(tms_test::bitwise_equal(single.particles().position, gather.particles().position));
  }
  // Resumed from a checkpoint, in memory and through a file: the same bits as the run that went on.
  const auto cp = gather.checkpoint();
  CHECK(!cp.wall_contacts.empty());
  const auto path = std::filesystem::temp_directory_path() / ("tms_walls_" + std::string(B::name) + ".ckpt");
  tms::write_checkpoint(path, cp);
  const auto from_file = tms::read_checkpoint<typename decltype(gather)::state_type>(path);
  std::filesystem::remove(path);
  CHECK(from_file.wall_contacts.size() == cp.wall_contacts.size());
  const auto laws = gather.law_table();
  decltype(gather) resumed(B{}, cp, laws, {}, gather.config(), die_walls(ps, R));
  decltype(gather) reread(B{}, from_file, laws, {}, gather.config(), die_walls(ps, R));
  for (int w : {2, 3}) CHECK(resumed.walls().report(w).position == gather.walls().report(w).position);  // the walls moved on
  gather.run(300);
  resumed.run(300);
  reread.run(300);
  CHECK(tms_test::bitwise_equal(resumed.particles().position, gather.particles().position));
  CHECK(tms_test::bitwise_equal(reread.particles().position, gather.particles().position));
  CHECK(resumed.walls().report(2).position == gather.walls().report(2).position);
  CHECK(resumed.walls().report(3).position == gather.walls().report(3).position);
  // This backend against the OpenMP one (the reductions that drive the punch sum in another order).
  auto host = die_run<tms::OpenMP>(tms::OpenMP{}, ps, R);
  auto dev = die_run<B>(B{}, ps, R);
  host.run(600);
  dev.run(600);
  const auto a = dev.particles(), b = host.particles();
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, tms::norm(a.position[i] - b.position[i]) / R);
  MESSAGE("backend " << std::string(B::name) << ": largest position difference to OpenMP " << worst << " R");
  CHECK(worst < 1e-9);
}

TEST_CASE_TEMPLATE("Walls: a particle sinters to a hot substrate at the closed-form rate, or only rests where it may slide",
                   B, TMS_TEST_BACKENDS) {
  // A sphere on a plane (R* = R, the law's R = 2 R): attraction (alpha/beta) pi 2R gamma, viscosity
  // pi r_c^4 / (2 beta Delta_b) with r_c^2 = 4 R delta; quasi-static, d delta/dt = alpha gamma Delta_b /
  // (4 R delta^2), so delta^3 = delta_0^3 + 3 alpha gamma Delta_b t / (4 R).
  using Law = tms::TmsContact<>;
  using Sim = tms::Simulation<B, Law, tms::Materials<2>, tms::Walls<tms::Plane>>;
  const double R = 1.015e-7, T = 1623.15, delta0 = 0.0297 * R;
  tms::ParticleSet ps;
  ps.add({0, 0, R - delta0}, R, {}, {}, T);
  const Law::Params sinters = Law::make();
  Law::Params slides = sinters;
  slides.selector.minimum_temperature = 1e30;  // the pair (powder, substrate) never sinters: Hertz-Mindlin only
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-2;  // the sintering viscosity is implicit; m / c_n is about 1.4 s at the start
  cfg.mass_scale = 1.8e19;
  cfg.material_densities = {3950, 3950};
  cfg.environment_temperature = T;
  const double t = 100;  // the closed form holds after a few m / c_n: within 0.5 % at 100 s
  const tms::ParhamiMcMeeking::Params& s = sinters.sintering;
  const double D = tms::ParhamiMcMeeking::diffusion_parameter(s, T);
  const double expected = std::cbrt(delta0 * delta0 * delta0 + 3 * s.alpha * s.surface_energy * D * t / (4 * R));
  for (bool sinter : {true, false}) {
    CAPTURE(sinter);
    typename Sim::wall_set_type walls;
    walls.add(tms::Plane{{0, 0, 0}, {0, 0, 1}}, {}, 1, tms::WallThermal::isothermal(T, 5.0));
    const auto laws = tms::PairTable<Law::Params, 2>::mixed([&](int, int b) { return b == 1 && !sinter ? slides : sinters; });
    Sim sim(B{}, ps, laws, {}, cfg, walls);
    sim.run(static_cast<int>(t / cfg.time_step));
    const double delta = R - sim.particles().position[0].z;
    if (sinter) CHECK(delta == tms_test::rel(expected).epsilon(0.01));
    else CHECK(delta == tms_test::rel(delta0).epsilon(1e-9));  // stress-free at the start: nothing moves it
    CHECK(sim.walls().report(0).contacts == 1);
  }
  CHECK(expected > 1.5 * delta0);  // the neck really grows
}

TEST_CASE("Walls: bad walls are refused with the wall, the key and the range") {
  using Sim = tms::Simulation<tms::OpenMP, tms::HertzMindlin, tms::Materials<2>, tms_test_walls::AllShapes>;
  Sim::wall_set_type walls;
  CHECK_THROWS_WITH_AS(walls.add(tms::Plane{{0, 0, 0}, {0, 0, 0}}), doctest::Contains("wall 0 (plane): normal"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(walls.add(tms::Disc{{0, 0, 0}, {0, 0, 1}, -1.0}), doctest::Contains("radius = -1"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(walls.add(tms::CylinderWall{{0, 0, 0}, {0, 0, 1}, 1.0},
                                 tms::WallMotion::pressure_controlled({.pressure = 1e5, .approach_speed = 1})),
                       doctest::Contains("must be flat"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(walls.add(tms::Plane{{0, 0, 0}, {0, 0, 1}},
                                 tms::WallMotion::pressure_controlled({.pressure = 1e5, .approach_speed = 1})),
                       doctest::Contains("motion.area = 0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(walls.add(tms::Disc{{0, 0, 0}, {0, 0, 1}, 1.0},
                                 tms::WallMotion::pressure_controlled({.pressure = 1e5, .approach_speed = 0})),
                       doctest::Contains("motion.approach_speed = 0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(walls.add(tms::Plane{{0, 0, 0}, {0, 0, 1}}, {}, 0, tms::WallThermal::isothermal(-5, 1)),
                       doctest::Contains("thermal.temperature = -5"), std::invalid_argument);
  CHECK(walls.empty());
  walls.add(tms::Plane{{0, 0, 0}, {0, 0, 1}}, {}, 2);  // material 2 of a two-material simulation
  tms::ParticleSet ps;
  ps.add({0, 0, 1}, 0.1);
  const auto law = tms::HertzMindlin::make(1e9, 0.3, 0.5);
  CHECK_THROWS_WITH_AS(Sim(tms::OpenMP{}, ps, law, {}, {}, walls), doctest::Contains("wall 0 (plane) has material 2; allowed: 0 to 1"),
                       std::invalid_argument);
  Sim::wall_set_type good;
  good.add(tms::Plane{{0, 0, 0}, {0, 0, 1}});
  Sim sim(tms::OpenMP{}, ps, law, {}, {}, good);
  CHECK_THROWS_WITH_AS(sim.walls().report(3), doctest::Contains("wall 3 does not exist; allowed: 0 to 0"), std::out_of_range);
  CHECK_THROWS_WITH_AS(sim.walls().set_pressure(0, 1e5), doctest::Contains("is not pressure-controlled"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(tms::HertzMindlin::make(HUGE_VAL, 0.3, HUGE_VAL, 0.3, 0.5), doctest::Contains("finite for one"),
                       std::invalid_argument);
}

TEST_CASE("Walls: ParaView output draws every wall with its force, listed beside the particles in a .pvd") {
  using namespace tms_test_walls;
  const double R = 1e-4;
  auto sim = die_run<tms::OpenMP>(tms::OpenMP{}, tms_test::lattice_cloud(64, R, 3), R);
  sim.run(200);
  const std::string vtp = tms::walls_vtp_text(sim.walls().set(), sim.walls().reports(), tms::bounding_box(sim.particles()));
  CHECK(vtp.find("<VTKFile type=\"PolyData\"") != std::string::npos);
  CHECK(vtp.find("NumberOfPolys=\"67\"") != std::string::npos);  // plane 1, cylinder 64, disc 1, rectangle 1
  CHECK(vtp.find("NumberOfPoints=\"" + std::to_string(4 + 64 * 4 + 64 + 4) + "\"") != std::string::npos);
  CHECK(vtp.find("Name=\"pressure\"") != std::string::npos);
  const std::string pvd = tms::pvd_text({{0.5, "particles_1.vtu"}, {0.5, "walls_1.vtp", 1}});
  CHECK(pvd.find("part=\"1\" file=\"walls_1.vtp\"") != std::string::npos);
  CHECK(pvd.find("part=\"0\" file=\"particles_1.vtu\"") != std::string::npos);
  const auto dir = std::filesystem::temp_directory_path() / "tms_walls_vtp";
  std::filesystem::create_directories(dir);
  tms::write_walls_vtp(dir / "walls.vtp", sim.walls(), tms::bounding_box(sim.particles()));
  CHECK(std::filesystem::file_size(dir / "walls.vtp") == vtp.size());
  std::filesystem::remove_all(dir);
}
