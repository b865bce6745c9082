// Packings under the TMS law on every backend (MODEL.md 3.2, 3.3): free sintering at 1350 C densifies
// monotonically with rising coordination and necks; with necks up to r_c/R = 0.8, a hold at 1110 C, a
// 10 C/min ramp across T_min and a cooling segment stay stable at dt = 1e-3 s (where an explicit
// viscosity diverges).
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "test_sintering_pair.hpp"
#include "tms/contact/regime.hpp"
#include "tms/contact/tms_law.hpp"
#include "tms/core/simulation.hpp"

namespace tms_test_sintering {

struct Random {  // splitmix64, deterministic test inputs
  std::uint64_t s;
  double uniform(double a, double b) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return a + (b - a) * static_cast<double>(z >> 11) * 0x1.0p-53;
  }
};

// A ball of equal spheres on an fcc lattice of nearest-neighbour distance `spacing`, each site shifted
// by up to +-jitter per coordinate and a fraction `vacancy` of the sites left empty: contacts of
// varied overlap, coordination below 12, no second-neighbour contacts (sqrt 2 spacing > 2R).
inline tms::ParticleSet fcc_ball(double R, double spacing, double jitter, double vacancy, double ball_radius, double T,
                                 std::uint64_t seed) {
  Random rng{seed};
  tms::ParticleSet ps;
  const double L = spacing * std::sqrt(2.0);  // cubic cell
  const int n = static_cast<int>(ball_radius / L) + 1;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      for (int c = -n; c <= n; ++c)
        for (const auto& q : basis) {
          const tms::Vec3 x{(a + q[0]) * L, (b + q[1]) * L, (c + q[2]) * L};
          const double keep = rng.uniform(0, 1);
          const tms::Vec3 shift{rng.uniform(-jitter, jitter), rng.uniform(-jitter, jitter), rng.uniform(-jitter, jitter)};
          if (tms::norm(x) > ball_radius || keep < vacancy) continue;
          ps.add(x + shift, R, {}, {}, T);
        }
  return ps;
}

// What the tests watch in a packing.
struct PackingState {
  double gyration2 = 0;    // mean |x - centroid|^2 [m^2]
  double coordination = 0; // 2 contacts / N, contacts with delta > 0
  double mean_neck = 0;    // <r_c/R> over the contacts
  double max_neck = 0;     // max r_c/R
  double max_overlap = 0;  // max delta [m]
  double max_speed = 0;    // max |v| [m/s]
  tms::RegimeCounts regimes;
};

template <class Sim>
PackingState observe(const Sim& sim) {
  const tms::ParticleSet p = sim.particles();
  PackingState s;
  const std::size_t n = p.size();
  tms::Vec3 centre{};
  for (std::size_t i = 0; i < n; ++i) centre += p.position[i] / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.gyration2 += norm2(p.position[i] - centre) / static_cast<double>(n);
    s.max_speed = std::fmax(s.max_speed, tms::norm(p.velocity[i]));
  }
  const auto contacts = sim.contacts();
  std::size_t touching = 0;
  for (const auto& c : contacts) {
    if (!(c.overlap > 0)) continue;
    const double R = 2.0 * p.radius[c.i] * p.radius[c.j] / (p.radius[c.i] + p.radius[c.j]);  // 2 R*
    const double neck = std::sqrt(2.0 * R * c.overlap) / R;                                   // r_c / R
    ++touching;
    s.mean_neck += neck;
    s.max_neck = std::fmax(s.max_neck, neck);
    s.max_overlap = std::fmax(s.max_overlap, c.overlap);
  }
  s.mean_neck /= static_cast<double>(touching);
  s.coordination = 2.0 * static_cast<double>(touching) / static_cast<double>(n);
  s.regimes = tms::count_regimes(contacts);
  return s;
}

// The stiff viscosity applied explicitly (what MODEL.md 3.2 warns against): the same law with its
// damping moved into `force`, so the integrator takes the explicit kick.
template <class Law>
struct ExplicitViscosity {
  using Params = typename Law::Params;
  using State = typename Law::State;
  static TMS_HD TMS_INLINE State initial_state(const Params& p, const tms::ContactGeometry& g, bool at_start) {
    return Law::initial_state(p, g, at_start);
  }
  static TMS_HD TMS_INLINE tms::ContactForce eval(const Params& p, const tms::ContactGeometry& g, State& s) {
    tms::ContactForce f = Law::eval(p, g, s);
    const double vn = dot(g.relative_velocity, g.normal);
    const tms::Vec3 vt = g.relative_velocity - vn * g.normal;
    f.force -= f.normal_damping * vn * g.normal + f.tangential_damping * vt;
    f.normal_damping = f.tangential_damping = 0;
    return f;
  }
};

// ~570 spheres with wide necks, <r_c/R> = 0.68 and up to 0.82 (fcc at 1.77 R, jitter +-0.045 R): a few
// contacts start beyond delta_max, under repulsion.
inline tms::ParticleSet wide_neck_ball(double T, std::uint64_t seed = 7) {
  return fcc_ball(radius, 1.77 * radius, 0.045 * radius, 0.15, 8.5 * radius, T, seed);
}

}  // namespace tms_test_sintering

TEST_CASE_TEMPLATE("sintering: a packing held at 1350 C densifies monotonically, coordination and necks rise", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_sintering;
  using Law = tms::TmsContact<>;
  const double R = radius, dmax = 0.32 * R;
  // ~1250 spheres: fcc at 1.995 R, jitter +-0.02 R, 15 % vacancies: like a green body, coordination
  // 5.5, green overlaps of a few % of R, and many neighbours a small gap away
  const tms::ParticleSet green = fcc_ball(R, 1.995 * R, 0.02 * R, 0.15, 12.5 * R, 1350 + celsius, 11);
  REQUIRE(green.size() > 1000);
  tms::Simulation<B, Law> sim(B{}, green, Law::make(), {}, model_config());
  const PackingState start = observe(sim);
  PackingState last = start;
  int monotone = 0, samples = 0;
  for (int k = 0; k < 12; ++k) {  // 3 s: necks double, the ball shrinks, gaps close
    sim.run(250);
    const PackingState now = observe(sim);
    ++samples;
    if (now.gyration2 < last.gyration2) ++monotone;
    CHECK(now.max_overlap < dmax * 1.001);
    CHECK(now.regimes.elastic == 0);
    last = now;
  }
  INFO("coordination " << start.coordination << " -> " << last.coordination << ", <r_c/R> " << start.mean_neck << " -> "
                       << last.mean_neck << ", R_g^2 ratio " << last.gyration2 / start.gyration2);
  CHECK(monotone == samples);                               // shrinks at every sample
  CHECK(last.gyration2 < start.gyration2 * (1 - 1e-3));      // and measurably
  CHECK(last.coordination > start.coordination + 0.05);
  CHECK(last.mean_neck > start.mean_neck * 1.5);
}

TEST_CASE_TEMPLATE("sintering: necks up to r_c/R = 0.8 held at 1110 C stay stable at dt = 1e-3 s (explicit diverges)", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_sintering;
  using Law = tms::TmsContact<>;
  const double R = radius, T = 1110 + celsius;
  const tms::ParticleSet ps = wide_neck_ball(T);
  tms::Simulation<B, Law> sim(B{}, ps, Law::make(), {}, model_config());
  const PackingState start = observe(sim);
  REQUIRE(start.max_neck > 0.8);
  REQUIRE(start.max_neck < 0.85);
  // creeping (~1e-15 m per step, the deepest overlaps pushed out by the repulsion against c_n ~ 3e6
  // kg/s), far from what an instability produces (> 0.05 R per step), and not growing
  double first_speed = 0;
  for (int k = 0; k < 3; ++k) {
    CHECK_NOTHROW(sim.run(1000));
    const PackingState now = observe(sim);
    if (k == 0) first_speed = now.max_speed;
    CHECK(now.max_speed * 1e-3 < 1e-6 * R);
    CHECK(now.max_speed <= 1.5 * first_speed);
    CHECK(now.max_overlap < start.max_overlap + 1e-3 * R);
    CHECK(now.regimes.elastic == 0);
    CHECK(now.regimes.sintering_repulsion > 0);
  }
  // no chatter: velocities do not reverse from one step to the next (the Jacobi factor
  // (m - dt c)/(m + dt c) is negative here, but its transient has died out)
  std::vector<tms::Vec3> previous = sim.particles().velocity;
  std::size_t reversals = 0;
  for (int k = 0; k < 20; ++k) {
    sim.step();
    const std::vector<tms::Vec3> v = sim.particles().velocity;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (dot(v[i], previous[i]) < 0) ++reversals;
    previous = v;
  }
  CHECK(reversals <= ps.size() / 100);
  // the same packing with the viscosity applied explicitly: m*/c_n ~ 5e-5 s << dt, it blows up
  tms::Simulation<B, ExplicitViscosity<Law>> explicit_sim(B{}, ps, Law::make(), {}, model_config());
  CHECK_THROWS_AS(explicit_sim.run(3000), tms::InstabilityError);
}

TEST_CASE_TEMPLATE("sintering: necks up to r_c/R = 0.8 on a 10 C/min ramp across T_min and back stay stable", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_sintering;
  using Law = tms::TmsContact<>;
  const Law::Params law = Law::make();
  const double R = radius, Tmin = law.selector.minimum_temperature, rate = 10.0 / 60.0;  // 10 C/min [K/s]
  // 598.5 s into a ramp from 1000 C: T_min - 0.25 K, with +-0.25 K between particles, so the contacts
  // cross T_min one by one during the 3 s run; then a cooling segment at -10 C/min back across it.
  tms::ParticleSet ps = wide_neck_ball(Tmin - 0.25);
  Random rng{3};
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.temperature[i] += rng.uniform(-0.25, 0.25);
    ps.flags[i] = tms::flag::outer;
  }
  for (double direction : {+1.0, -1.0}) {
    CAPTURE(direction);
    tms::Simulation<B, Law, RampHeat> sim(B{}, ps, law, ramp_heat(direction * rate), model_config());
    sim.step();  // regimes are decided in the step
    const PackingState start = observe(sim);
    REQUIRE(start.max_neck > 0.79);
    std::size_t elastic_min = start.regimes.elastic, elastic_max = start.regimes.elastic;
    for (int k = 0; k < 12; ++k) {
      CHECK_NOTHROW(sim.run(250));
      const PackingState now = observe(sim);
      CHECK(now.max_speed * 1e-3 < 1e-6 * R);  // creeping, as in the hold
      CHECK(now.max_overlap < start.max_overlap + 1e-3 * R);
      elastic_min = std::min(elastic_min, now.regimes.elastic);
      elastic_max = std::max(elastic_max, now.regimes.elastic);
    }
    const PackingState end = observe(sim);
    if (direction > 0) {  // heating: every contact ends up sintering
      CHECK(start.regimes.elastic > 0);
      CHECK(end.regimes.elastic == 0);
    } else {  // cooling, from the heated state: every contact ends up elastic about its sintered shape
      CHECK(start.regimes.sintering + start.regimes.sintering_repulsion > 0);
      CHECK(end.regimes.elastic == end.regimes.touching());
    }
    CHECK(elastic_max - elastic_min > start.regimes.touching() / 2);  // the switch happened during the run
    if (direction > 0) ps = sim.particles();  // cool from where the heating ended
  }
}
