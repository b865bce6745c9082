// The open core on every backend: models composed from outside the library. Laws that act across a
// gap (adhesion) and gap conduction against their closed forms; two materials in one impact against
// Hertz with each pair's mixed E*; per-material heat capacities and conductivities against the
// two-body exchange; a law's own couple (rolling resistance) against its closed-form decay with the
// angular momentum conserved; a user field read by a law; policies named in any order; a second
// storage layout that keeps the trajectories' bits.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/io/checkpoint.hpp>
#include <tms/io/particle_csv.hpp>
#include <tms/io/vtk.hpp>
#include <tms/tms.hpp>

#include "cases/test_core_mechanics.hpp"  // tms_test::random_cloud, bitwise_equal
#include "support/approx.hpp"

namespace tms_test_open {

// A pull of constant magnitude while the gap is below `range`, a linear spring once the pair touches.
struct ConstantPull {
  struct Params {
    double pull = 0;       // [N]
    double range = 0;      // [m]
    double stiffness = 0;  // [N/m]
  };
  struct State {};
  static double interaction_range(const Params& p) { return p.range; }
  static TMS_HD State initial_state(const Params&, const tms::ContactGeometry&, bool) { return {}; }
  static TMS_HD tms::ContactForce eval(const Params& p, const tms::ContactGeometry& g, State&) {
    tms::ContactForce f;
    if (!(g.overlap > -p.range)) return f;
    f.force = ((g.overlap > 0 ? p.stiffness * g.overlap : 0.0) - p.pull) * g.normal;  // on j, repulsive > 0
    return f;
  }
};
// The same law without a declared range: the core calls it for touching pairs only.
struct ConstantPullTouching {
  using Params = ConstantPull::Params;
  using State = ConstantPull::State;
  static TMS_HD State initial_state(const Params&, const tms::ContactGeometry&, bool) { return {}; }
  static TMS_HD tms::ContactForce eval(const Params& p, const tms::ContactGeometry& g, State& s) {
    return ConstantPull::eval(p, g, s);
  }
};

// Conduction across a gap up to `range`, with a fixed conductance.
struct GapConduction {
  struct Params {
    double conductance = 0;  // G [W/K]
    double range = 0;        // [m]
  };
  static double interaction_range(const Params& p) { return p.range; }
  static TMS_HD double conductance(const Params& p, const tms::ContactGeometry& g) {
    return g.overlap > -p.range ? p.conductance : 0.0;
  }
  static TMS_HD double heat_into_i(const Params& p, const tms::ContactGeometry& g) {
    return conductance(p, g) * (g.temperature_j - g.temperature_i);
  }
};

// A bonded linear spring about the overlap the pair started at (no tangential force) and a viscous
// rolling couple on the relative spin perpendicular to n: M_j = -c_r (w_j - w_i)_perp, M_i = -M_j.
struct SpringWithRollingDamping {
  using pair_fields = tms::FieldList<tms::field::AngularVelocity>;  // the spins, beside the geometry
  using Geometry = tms::ContactGeometryWith<tms::field::AngularVelocity>;
  struct Params {
    double stiffness = 0;        // [N/m]
    double rolling_damping = 0;  // c_r [N m s]
  };
  struct State {
    double rest_overlap = 0;
  };
  static TMS_HD State initial_state(const Params&, const Geometry& g, bool) { return {g.overlap}; }
  static TMS_HD tms::ContactForceCouple eval(const Params& p, const Geometry& g, State& s) {
    tms::ContactForceCouple f;
    f.force = p.stiffness * (g.overlap - s.rest_overlap) * g.normal;
    const tms::Vec3 dw = g.field_j<tms::field::AngularVelocity>() - g.field_i<tms::field::AngularVelocity>();
    f.couple = -p.rolling_damping * (dw - tms::dot(dw, g.normal) * g.normal);
    return f;
  }
};

// A user field, and a law that reads it: a repulsion proportional to the two grain sizes' sum.
struct GrainSize {
  using value_type = double;
  static constexpr const char* name = "grain_size";
  static constexpr const char* unit = "m";
  static constexpr tms::FieldRole role = tms::FieldRole::state;
  static constexpr double default_value = 1e-6;
};
struct GrainPush {
  using pair_fields = tms::FieldList<GrainSize>;
  struct Params {
    double per_metre = 0;  // [N/m]
  };
  struct State {};
  static TMS_HD State initial_state(const Params&, const tms::ContactGeometryWith<GrainSize>&, bool) { return {}; }
  static TMS_HD tms::ContactForce eval(const Params& p, const tms::ContactGeometryWith<GrainSize>& g, State&) {
    tms::ContactForce f;
    f.force = p.per_metre * (g.field_i<GrainSize>() + g.field_j<GrainSize>()) * g.normal;
    return f;
  }
};

inline double sphere_mass(double rho, double R) { return rho * 4.0 / 3.0 * std::numbers::pi * R * R * R; }

}  // namespace tms_test_open

TEST_CASE_TEMPLATE("Open core: a law with an interaction range acts across the gap (constant pull, closed form)", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_open;
  const double R = 1e-4, rho = 2500, range = 0.1 * R, gap0 = 0.5 * range;
  tms::ParticleSet ps;
  ps.add({0, 0, 0}, R);
  ps.add({2 * R + gap0, 0, 0}, R);
  ps.add({0, 10 * R, 0}, R);  // 8 R from the others: beyond the range, stays at rest
  const ConstantPull::Params law{1e-6, range, 1e3};
  tms::SimulationConfig cfg;
  cfg.density = rho;
  cfg.time_step = 1e-7;
  cfg.skin = 0.01 * R;  // far narrower than the gap: only the range lists the pair
  tms::Simulation<B, ConstantPull> sim(B{}, ps, law, {}, cfg);
  CHECK(sim.interaction_reach() == range);
  CHECK(sim.neighbor_list().pair_count() == 1);
  // The gap closes at gap'' = -F / m* = -2F/m: leapfrog gives gap_n = gap0 - a dt^2 n (n + 1) / 2 exactly.
  const double m = sphere_mass(rho, R), a = 2 * law.pull / m, dt = cfg.time_step;
  const int n = 1000;
  sim.run(n);
  const auto p = sim.particles();
  const double gap = tms::norm(p.position[1] - p.position[0]) - 2 * R;
  CHECK(gap == tms_test::rel(gap0 - a * dt * dt * n * (n + 1) / 2).epsilon(1e-9));
  CHECK(gap == tms_test::rel(gap0 - 0.5 * a * (n * dt) * (n * dt)).epsilon(1e-3));  // the continuous solution
  CHECK(gap > 0);
  CHECK(p.velocity[2] == tms::Vec3{});  // out of range: nothing acts
  CHECK(p.position[2] == ps.position[2]);
  CHECK(std::abs(sim.linear_momentum().x) < 1e-12 * m * a * n * dt);

  // Without the declared range the core calls the law for touching pairs only: nothing moves.
  tms::Simulation<B, ConstantPullTouching> touching(B{}, ps, law, {}, cfg);
  CHECK(touching.neighbor_list().pair_count() == 0);
  touching.run(100);
  CHECK(touching.particles().position == ps.position);
}

TEST_CASE_TEMPLATE("Open core: a gap conduction mechanism exchanges heat across the gap (closed form, conserved)", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_open;
  using Heat = tms::Heat<tms::ConstantProperties, tms::Conduction, GapConduction>;
  static_assert(Heat::has_gapped_pair_mechanisms);
  const double R1 = 1e-4, R2 = 1.5e-4, rho = 3950, range = 0.2 * R1;
  tms::ParticleSet ps;
  ps.add({0, 0, 0}, R1, {}, {}, 300.0);
  ps.add({R1 + R2 + 0.5 * range, 0, 0}, R2, {}, {}, 500.0);
  ps.add({0, 10 * R2, 0}, R1, {}, {}, 400.0);  // beyond the range: keeps its temperature
  Heat::Params heat;
  const double cp = heat.properties.heat_capacity;
  const double C1 = sphere_mass(rho, R1) * cp, C2 = sphere_mass(rho, R2) * cp;
  tms::SimulationConfig cfg;
  cfg.density = rho;
  cfg.time_step = 1e-3;
  cfg.skin = 0.01 * R1;
  // G chosen so that one step takes 1e-3 of the difference: dt G (1/C1 + 1/C2) = 1e-3.
  heat.mechanism<GapConduction>() = {1e-3 / (cfg.time_step * (1 / C1 + 1 / C2)), range};
  const double G = heat.mechanism<GapConduction>().conductance;
  tms::Simulation<B, tms::NoForce, tms::Frozen, Heat> sim(B{}, ps, {}, heat, cfg);
  CHECK(sim.max_stable_heat_step() == tms_test::rel(std::min(C1, C2) / G).epsilon(1e-12));
  const double Q0 = sim.total_heat_content();
  const int n = 2000;
  sim.run(n);
  const auto p = sim.particles();
  // Explicit Euler: (T2 - T1)_n = (T2 - T1)_0 (1 - dt G (1/C1 + 1/C2))^n, exactly; the continuous exp within O(dt).
  const double dT = p.temperature[1] - p.temperature[0];
  CHECK(dT == tms_test::rel(200.0 * std::pow(1.0 - 1e-3, n)).epsilon(1e-10));
  CHECK(dT == tms_test::rel(200.0 * std::exp(-1e-3 * n)).epsilon(2e-3));
  CHECK(sim.total_heat_content() == tms_test::rel(Q0).epsilon(1e-14));  // conduction conserves heat
  CHECK(p.temperature[2] == 400.0);
}

TEST_CASE_TEMPLATE("Open core: two materials, each pair's impact matches Hertz with its own mixed E*", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_open;
  // Steel-like (0) and a light, soft (1) material: pairs 0-0, 0-1 and 1-1 collide head-on, far apart.
  const double E[2] = {2.1e11, 2.0e10}, nu[2] = {0.3, 0.35}, rho[2] = {7800, 2700};
  const double R = 1e-3, v0 = 0.2, gap = 1e-8;
  const int mats[3][2] = {{0, 0}, {0, 1}, {1, 1}};
  tms::ParticleSet ps;
  for (int k = 0; k < 3; ++k) {
    const double y = 10 * R * k;
    ps.add({-R - 0.5 * gap, y, 0}, R, {0.5 * v0, 0, 0}, {}, 298.15, 0, mats[k][0]);
    ps.add({R + 0.5 * gap, y, 0}, R, {-0.5 * v0, 0, 0}, {}, 298.15, 0, mats[k][1]);
  }
  using Law = tms::HertzMindlin;
  const auto laws = tms::PairTable<Law::Params, 2>::mixed([&](int a, int b) { return Law::make(E[a], nu[a], E[b], nu[b], 1.0, 0.0); });
  tms::SimulationConfig cfg;
  cfg.material_densities = {rho[0], rho[1]};
  double d_max[3], t_c[3];
  for (int k = 0; k < 3; ++k) {
    const int a = mats[k][0], b = mats[k][1];
    const double Es = tms::effective_youngs_modulus(E[a], nu[a], E[b], nu[b]);
    const double ma = sphere_mass(rho[a], R), mb = sphere_mass(rho[b], R), ms = ma * mb / (ma + mb), Rs = R / 2;
    d_max[k] = std::pow(15.0 * ms * v0 * v0 / (16.0 * Es * std::sqrt(Rs)), 0.4);
    t_c[k] = 0.8 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) * d_max[k] / v0;
  }
  cfg.time_step = std::min({t_c[0], t_c[1], t_c[2]}) / 2000;
  tms::Simulation<B, Law, tms::Materials<2>> sim(B{}, ps, laws, {}, cfg);
  double seen[3] = {0, 0, 0}, contact[3] = {0, 0, 0};
  for (int s = 0; s < 5000; ++s) {
    sim.step();
    const auto x = tms::to_host(sim.backend(), sim.arrays().position);
    for (int k = 0; k < 3; ++k) {
      const double overlap = 2 * R - tms::norm(x[2 * k + 1] - x[2 * k]);
      seen[k] = std::max(seen[k], overlap);
      if (overlap > 0) contact[k] += cfg.time_step;
    }
  }
  const auto p = sim.particles();
  for (int k = 0; k < 3; ++k) {
    CAPTURE(k);
    CHECK(seen[k] == tms_test::rel(d_max[k]).epsilon(0.01));
    CHECK(contact[k] == tms_test::rel(t_c[k]).epsilon(0.01));
    CHECK(p.velocity[2 * k + 1].x - p.velocity[2 * k].x == tms_test::rel(v0).epsilon(0.005));  // elastic
  }
  CHECK(d_max[0] != tms_test::rel(d_max[1]).epsilon(0.05));  // the three pairs really differ
  CHECK(d_max[1] != tms_test::rel(d_max[2]).epsilon(0.05));
  // Momentum with the per-material masses: conserved (it starts at m_b v0/2 - m_a v0/2 per pair).
  double P0 = 0;
  for (int k = 0; k < 3; ++k) P0 += 0.5 * v0 * (sphere_mass(rho[mats[k][0]], R) - sphere_mass(rho[mats[k][1]], R));
  CHECK(std::abs(sim.linear_momentum().x - P0) < 1e-12 * sphere_mass(rho[0], R) * v0);
  // A material id beyond the policy's is refused with its range.
  tms::ParticleSet bad = ps;
  bad.material[3] = 2;
  CHECK_THROWS_WITH_AS((tms::Simulation<B, Law, tms::Materials<2>>(B{}, bad, laws, {}, cfg)),
                       doctest::Contains("material 2; allowed: 0 to 1"), std::invalid_argument);
}

TEST_CASE_TEMPLATE("Open core: per-material heat capacity and conductivity in a two-body exchange (closed form)", B,
                   TMS_TEST_BACKENDS) {
  using Props = tms::PerMaterial<tms::ConstantProperties, tms::ConstantProperties>;
  using Heat = tms::Heat<Props, tms::Conduction>;
  const double R = 1e-4, delta = 0.01 * R, rho[2] = {3950, 6000};
  tms::ParticleSet ps;
  ps.add({0, 0, 0}, R, {}, {}, 300.0, 0, 0);
  ps.add({2 * R - delta, 0, 0}, R, {}, {}, 700.0, 0, 1);
  Heat::Params heat;
  heat.properties.material<0>() = {767.0, 32.9};   // alumina at 25 C (MODEL.md 4)
  heat.properties.material<1>() = {450.0, 2.0};    // a zirconia-like second material
  heat.mechanism<tms::Conduction>().minimum_factor = 1.0;  // f_res = 1: G = 2 r_c kappa_ij
  tms::SimulationConfig cfg;
  cfg.material_densities = {rho[0], rho[1]};
  const double C1 = tms_test_open::sphere_mass(rho[0], R) * 767.0, C2 = tms_test_open::sphere_mass(rho[1], R) * 450.0;
  const double kappa = 2 * 32.9 * 2.0 / (32.9 + 2.0), rc = std::sqrt(4 * (R / 2) * delta), G = 2 * rc * kappa;
  cfg.time_step = 1e-3 / (G * (1 / C1 + 1 / C2));
  tms::Simulation<B, tms::NoForce, tms::Frozen, Heat, tms::Materials<2>> sim(B{}, ps, {}, heat, cfg);
  CHECK(sim.max_stable_heat_step() == tms_test::rel(std::min(C1, C2) / G).epsilon(1e-9));
  const int n = 3000;
  sim.run(n);
  const auto p = sim.particles();
  CHECK(p.temperature[1] - p.temperature[0] == tms_test::rel(400.0 * std::pow(1 - 1e-3, n)).epsilon(1e-9));
  CHECK(C1 * p.temperature[0] + C2 * p.temperature[1] == tms_test::rel(C1 * 300 + C2 * 700).epsilon(1e-13));
}

TEST_CASE_TEMPLATE("Open core: a law's own couple (rolling resistance) decays the relative rolling as its closed form says",
                   B, TMS_TEST_BACKENDS) {
  using namespace tms_test_open;
  using Law = SpringWithRollingDamping;
  const double R1 = 1e-4, R2 = 0.7e-4, rho = 2500;
  tms::ParticleSet ps;
  ps.add({0, 0, 0}, R1, {}, {3, 2, -1});
  ps.add({R1 + R2 - 1e-7, 0, 0}, R2, {}, {-1, 4, 2});
  const double I1 = 0.4 * sphere_mass(rho, R1) * R1 * R1, I2 = 0.4 * sphere_mass(rho, R2) * R2 * R2;
  tms::SimulationConfig cfg;
  cfg.density = rho;
  cfg.time_step = 1e-6;
  const Law::Params law{1e3, 1e-3 / (cfg.time_step * (1 / I1 + 1 / I2))};  // dt c_r (1/I1 + 1/I2) = 1e-3
  using Sim = tms::Simulation<B, Law>;
  static_assert(Sim::physics_type::couples);
  Sim sim(B{}, ps, law, {}, cfg);
  const tms::Vec3 L0 = sim.angular_momentum();
  const int n = 1500;
  sim.run(n);
  const auto p = sim.particles();
  // Relative spin perpendicular to n = x: (y, z) decay by (1 - 1e-3)^n (explicit spin update); along n it stays.
  const tms::Vec3 dw = p.angular_velocity[1] - p.angular_velocity[0];
  const double decay = std::pow(1 - 1e-3, n);
  CHECK(dw.y == tms_test::rel(2.0 * decay).epsilon(1e-10));
  CHECK(dw.z == tms_test::rel(3.0 * decay).epsilon(1e-10));
  CHECK(dw.x == tms_test::rel(-4.0).epsilon(1e-14));
  CHECK(dw.y == tms_test::rel(2.0 * std::exp(-1e-3 * n)).epsilon(2e-3));  // the continuous decay
  // A pure couple: the pair's angular momentum is conserved (the centres do not move).
  const tms::Vec3 L = sim.angular_momentum();
  const double scale = I1 * 5.0;
  CHECK(std::abs(L.x - L0.x) < 1e-13 * scale);
  CHECK(std::abs(L.y - L0.y) < 1e-13 * scale);
  CHECK(std::abs(L.z - L0.z) < 1e-13 * scale);
  CHECK(tms::norm(p.position[0] - ps.position[0]) < 1e-15);
}

TEST_CASE_TEMPLATE("Open core: a user field is stored, read by a law, carried through downloads and checkpoints", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_open;
  using Sim = tms::Simulation<B, GrainPush, tms::SoA<GrainSize>>;
  const double R = 1e-4, rho = 2500, delta = 1e-7;
  tms::ParticleSet ps;
  ps.add({0, 0, 0}, R);
  ps.add({2 * R - delta, 0, 0}, R);
  ps.add({0, 10 * R, 0}, R);
  ps.field("grain_size") = {2e-6, 3e-6, 4e-6};
  tms::SimulationConfig cfg;
  cfg.density = rho;
  cfg.time_step = 1e-6;
  const GrainPush::Params law{10.0};
  Sim sim(B{}, ps, law, {}, cfg);
  sim.step();
  const auto p = sim.particles();
  // One leapfrog kick: v_j = dt F / m with F = k (g_i + g_j), along +x on particle 1.
  const double F = law.per_metre * (2e-6 + 3e-6), m = sphere_mass(rho, R);
  CHECK(p.velocity[1].x == tms_test::rel(cfg.time_step * F / m).epsilon(1e-13));
  CHECK(p.velocity[0].x == tms_test::rel(-cfg.time_step * F / m).epsilon(1e-13));
  const tms::FieldValues* g = p.find_field("grain_size");
  REQUIRE(g != nullptr);
  CHECK(g->values == std::vector<double>{2e-6, 3e-6, 4e-6});
  // A checkpoint holds the field; a simulation made from it continues with the same bits.
  const auto cp = sim.checkpoint();
  Sim resumed(B{}, cp, law, {}, cfg);
  sim.run(5);
  resumed.run(5);
  CHECK(tms_test::bitwise_equal(sim.particles().position, resumed.particles().position));
  CHECK(resumed.particles().find_field("grain_size")->values == g->values);
  // A set without the field takes the tag's default; a field of the wrong length is refused.
  ps.fields.clear();
  Sim defaulted(B{}, ps, law, {}, cfg);
  CHECK(defaulted.particles().find_field("grain_size")->values == std::vector<double>(3, 1e-6));
  ps.field("grain_size") = {1e-6};
  CHECK_THROWS_WITH_AS(Sim(B{}, ps, law, {}, cfg), doctest::Contains("'grain_size' holds 1 values"), std::invalid_argument);
}

TEST_CASE("Open core: a user field flows into particle CSV, VTU and checkpoint files without editing the core") {
  using namespace tms_test_open;
  using Sim = tms::Simulation<tms::OpenMP, GrainPush, tms::SoA<GrainSize>>;
  tms::ParticleSet ps;
  ps.add({0, 0, 0}, 1e-4);
  ps.add({2e-4 - 1e-7, 0, 0}, 1e-4);
  ps.field("grain_size") = {2e-6, 0.1 + 0.2};  // 0.30000000000000004: every digit must survive
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 1e-6;
  Sim sim(tms::OpenMP{}, ps, GrainPush::Params{10.0}, {}, cfg);
  sim.run(3);
  const tms::ParticleSet p = sim.particles();
  // Particle CSV: a grain_size column, read back bit for bit by a reader told of the storage's fields.
  const std::string csv = tms::io::format_particle_csv(p);
  CHECK(csv.rfind("x,y,z,radius,vx,vy,vz,wx,wy,wz,temperature,flags,material,grain_size\n", 0) == 0);
  const auto fields = tms::io::csv_user_fields<Sim::storage_type>();
  REQUIRE(fields.size() == 1);
  const tms::ParticleSet q = tms::io::parse_particle_csv(csv, "grains.csv", 298.15, fields);
  REQUIRE(q.find_field("grain_size") != nullptr);
  CHECK(q.find_field("grain_size")->values == p.find_field("grain_size")->values);
  CHECK(tms_test::bitwise_equal(q.position, p.position));
  CHECK_THROWS_WITH_AS(tms::io::parse_particle_csv(csv, "grains.csv"), doctest::Contains("unknown column 'grain_size'"),
                       tms::io::FormatError);  // a reader not told of it refuses it
  // VTU: a data array named after the field.
  const std::string vtu = tms::vtu_text(p);
  CHECK(vtu.find("Name=\"grain_size\"") != std::string::npos);
  CHECK(vtu.find("2e-06 0.3\n") != std::string::npos);
  // Checkpoint: the field round trips, and a simulation resumed from the file continues the same bits.
  const auto cp = sim.checkpoint();
  const std::string bytes = tms::checkpoint_bytes(cp, "grains");
  const auto path = std::filesystem::temp_directory_path() / "tms_test_open_grains.ckpt";
  tms::write_checkpoint(path, cp, "grains");
  const auto back = tms::read_checkpoint<Sim::state_type>(path, "grains");
  std::filesystem::remove(path);
  REQUIRE(back.particles.find_field("grain_size") != nullptr);
  CHECK(back.particles.find_field("grain_size")->values == p.find_field("grain_size")->values);
  Sim resumed(tms::OpenMP{}, back, GrainPush::Params{10.0}, {}, cfg);
  sim.run(4);
  resumed.run(4);
  CHECK(tms_test::bitwise_equal(sim.particles().position, resumed.particles().position));
  CHECK(bytes.size() > 8 + 2 * 8 * 3 * 3);
}

TEST_CASE("Open core: policies are named in any order, the rest take their defaults") {
  using Law = tms::TmsContact<>;
  using Heat = tms::Heat<tms::AluminaProperties, tms::Conduction>;
  using A = tms::Simulation<tms::OpenMP, Law, Heat, tms::FusedSchedule>;
  using C = tms::Simulation<tms::OpenMP, tms::FusedSchedule, Heat, Law>;
  static_assert(std::is_same_v<A::law_type, Law> && std::is_same_v<C::law_type, Law>);
  static_assert(std::is_same_v<A::heat_type, Heat> && std::is_same_v<C::heat_type, Heat>);
  static_assert(std::is_same_v<A::schedule_type, tms::FusedSchedule> && std::is_same_v<C::schedule_type, tms::FusedSchedule>);
  static_assert(std::is_same_v<A::integrator_type, tms::Leapfrog> && std::is_same_v<A::search_type, tms::VerletSearch>);
  static_assert(std::is_same_v<A::storage_type, tms::SoA<>> && A::materials == 1);
  using D = tms::Simulation<tms::OpenMP, tms::Heat<tms::ConstantProperties, tms::Conduction>, tms::Frozen>;
  static_assert(std::is_same_v<D::law_type, tms::NoForce>);  // no law named: nothing exerts a force
  static_assert(std::is_same_v<D::schedule_type, tms::GatherSchedule>);  // the backend's default
  static_assert(tms::detail::kinds_of<tms::OpenMP, int>() == 0);  // not a policy: refused
  static_assert(tms::detail::kinds_of<tms::OpenMP, Law>() == 1 && tms::detail::kinds_of<tms::OpenMP, tms::SoA<>>() == 1);
}

TEST_CASE_TEMPLATE("Open core: the float-outputs storage keeps every trajectory bit and rounds only the outputs", B,
                   TMS_TEST_BACKENDS) {
  const auto ps = tms_test::random_cloud(300, 1e-4, 7, 0.3);
  const auto law = tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.5);
  tms::SimulationConfig cfg;
  cfg.density = 2500;
  cfg.time_step = 2e-7;
  cfg.gravity = {0, 0, -9.81e3};
  tms::Simulation<B, tms::HertzMindlin> plain(B{}, ps, law, {}, cfg);
  tms::Simulation<B, tms::HertzMindlin, tms::SoAFloatOutputs<>> compact(B{}, ps, law, {}, cfg);
  plain.run(400);
  compact.run(400);
  CHECK(tms_test::bitwise_equal(plain.particles().position, compact.particles().position));
  CHECK(tms_test::bitwise_equal(plain.particles().velocity, compact.particles().velocity));
  const auto f = plain.arrays().template download<tms::field::Force>(plain.backend());
  const auto g = compact.arrays().template download<tms::field::Force>(compact.backend());
  static_assert(std::is_same_v<typename decltype(compact.arrays().force)::value_type, tms::Vec3f>);
  bool rounded = true;
  for (std::size_t i = 0; i < f.size(); ++i)
    rounded = rounded && g[i].x == static_cast<double>(static_cast<float>(f[i].x)) &&
              g[i].z == static_cast<double>(static_cast<float>(f[i].z));
  CHECK(rounded);
  CHECK(compact.memory_bytes() < plain.memory_bytes());
}
