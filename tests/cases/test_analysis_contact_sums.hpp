// The contact and particle observables reduced on the backend (tms/analysis/contact_sums.hpp,
// particle_sums.hpp) against the host functions over the downloaded particles and contact list
// (necks.hpp, density.hpp, regime.hpp, shrinkage.hpp, profiles.hpp), on a TMS firing with both regimes
// present, and the sample's size on larger samples with and without ties.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <cmath>
#include <cstring>

#include <tms/analysis/contact_sums.hpp>
#include <tms/analysis/density.hpp>
#include <tms/analysis/necks.hpp>
#include <tms/analysis/particle_sums.hpp>
#include <tms/analysis/profiles.hpp>
#include <tms/analysis/shrinkage.hpp>
#include <tms/backend/openmp.hpp>  // after the library headers on purpose: the order must not matter

#include "cases/test_core_mechanics.hpp"  // random_cloud
#include "cases/test_core_schedule.hpp"  // green_body_across_t_min

namespace tms_test_sums {
// A TMS firing across T_min, after 300 steps: contacts of both regimes.
template <class B>
struct FiredBody {
  using Law = tms::TmsContact<>;
  Law::Params law = Law::make();
  tms::Simulation<B, Law> sim;
  FiredBody()
      : sim(B{}, tms_test_schedule::green_body_across_t_min<B>(law.selector.minimum_temperature), law, {}, config()) {
    sim.run(300);
  }
  static tms::SimulationConfig config() {
    tms::SimulationConfig cfg;
    cfg.time_step = 1e-3;
    cfg.mass_scale = 1.8e19;
    return cfg;
  }
};
}  // namespace tms_test_sums

TEST_CASE_TEMPLATE("contact_sums: backend reductions equal the host observables of the contact list", B,
                   TMS_TEST_BACKENDS) {
  tms_test_sums::FiredBody<B> body;
  const auto& sim = body.sim;
  const tms::ParticleSet p = sim.particles();
  const auto recs = sim.contacts();
  const tms::ContactSums cs = tms::contact_sums(sim);
  const tms::NeckStatistics host = tms::neck_statistics(p, recs), dev = cs.necks();
  REQUIRE(host.contacts > 1000);
  CHECK(dev.contacts == host.contacts);
  CHECK(dev.particles == host.particles);
  CHECK(dev.mean_coordination == host.mean_coordination);
  CHECK(dev.mean_neck_ratio == tms_test::rel(host.mean_neck_ratio).epsilon(1e-12));
  CHECK(dev.mean_neck_ratio_squared == tms_test::rel(host.mean_neck_ratio_squared).epsilon(1e-12));
  const tms::RegimeCounts rh = tms::count_regimes(recs);
  CHECK(cs.regimes.elastic == rh.elastic);
  CHECK(cs.regimes.sintering == rh.sintering);
  CHECK(cs.regimes.sintering_repulsion == rh.sintering_repulsion);
  CHECK(rh.elastic > 0);
  CHECK(rh.sintering > 0);
  const tms::SampleDimensions d = tms::sample_dimensions(p);
  const double probe = 0.3 * d.diameter;
  const double local = tms::local_solid_fraction(p, tms::probe_lens_volume(sim, d.centre, probe), d.centre, probe);
  CHECK(local == tms_test::rel(tms::local_solid_fraction(p, recs, d.centre, probe)).epsilon(1e-12));
  CHECK(local > 0.5);
  CHECK(local < 0.8);
}

TEST_CASE_TEMPLATE("contact_sums: the sums do not depend on which pairs that do not touch the list holds", B,
                   TMS_TEST_BACKENDS) {
  // The same state resumed with a skin of a radius and with almost none: the first list holds
  // thousands of pairs more (past the host backend's reduction chunk of 2048), the sums over contacts keep their
  // bits (each particle's row summed, then the rows: a listed pair that does not touch adds +0.0). A
  // system gathered from MPI ranks lists only the pairs that touch or are live, and relies on this.
  tms_test_sums::FiredBody<B> body;
  const auto cp = body.sim.checkpoint();
  const double R = cp.particles.radius[0];
  auto resumed = [&](double skin) {
    tms::SimulationConfig cfg = tms_test_sums::FiredBody<B>::config();
    cfg.skin = skin;
    return tms::Simulation<B, tms::TmsContact<>>(B{}, cp, body.law, {}, cfg);
  };
  const auto wide = resumed(R), narrow = resumed(1e-4 * R);
  REQUIRE(wide.neighbor_list().pair_count() > 2 * 2048);
  REQUIRE(wide.neighbor_list().pair_count() > narrow.neighbor_list().pair_count() + 2048);
  const tms::ContactSums a = tms::contact_sums(wide), b = tms::contact_sums(narrow);
  CHECK(a.contacts == b.contacts);
  CHECK(std::memcmp(&a.neck_ratio_sum, &b.neck_ratio_sum, sizeof(double)) == 0);
  CHECK(std::memcmp(&a.neck_ratio_squared_sum, &b.neck_ratio_squared_sum, sizeof(double)) == 0);
  const tms::SampleDimensions d = tms::sample_dimensions(wide);
  const double va = tms::probe_lens_volume(wide, d.centre, 0.3 * d.diameter), vb = tms::probe_lens_volume(narrow, d.centre, 0.3 * d.diameter);
  CHECK(va > 0);
  CHECK(std::memcmp(&va, &vb, sizeof(double)) == 0);
}

TEST_CASE_TEMPLATE("particle_sums: backend reductions equal the host observables of the particles", B, TMS_TEST_BACKENDS) {
  tms_test_sums::FiredBody<B> body;
  const auto& sim = body.sim;
  const tms::ParticleSet p = sim.particles();
  const auto recs = sim.contacts();
  const tms::SampleDimensions host = tms::sample_dimensions(p), dev = tms::sample_dimensions(sim);
  CHECK(dev.height == host.height);  // extremes and the same sums over the same values
  CHECK(dev.diameter == tms_test::rel(host.diameter).epsilon(1e-13));
  CHECK(dev.centre.x == tms_test::rel(host.centre.x).epsilon(1e-12));
  CHECK(dev.centre.z == host.centre.z);
  CHECK(dev.volume == tms_test::rel(host.volume).epsilon(1e-12));
  const double R = p.radius[0];
  for (const double probe : {2.0 * R, 0.3 * host.diameter}) {
    CHECK(tms::probe_average_temperature(sim, host.centre, probe) ==
          tms_test::rel(tms::probe_average(p, p.temperature, host.centre, probe)).epsilon(1e-12));
    CHECK(tms::local_solid_fraction(sim, host.centre, probe) ==
          tms_test::rel(tms::local_solid_fraction(p, recs, host.centre, probe)).epsilon(1e-12));
  }
  // a probe outside the sample: no particle reaches it
  CHECK(std::isnan(tms::probe_average_temperature(sim, host.centre + tms::Vec3{10 * host.diameter, 0, 0}, 2 * R)));
  double ws = 0, ts = 0, so = 0, dmin = HUGE_VAL, dc = HUGE_VAL, Tc = 0;
  std::size_t no = 0;
  const tms::Vec3 q = host.centre + tms::Vec3{0.1 * host.diameter, 0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v = p.radius[i] * p.radius[i] * p.radius[i];
    ws += v, ts += v * p.temperature[i];
    if (p.flags[i] & tms::flag::outer) so += p.temperature[i], ++no;
    dmin = std::min(dmin, tms::norm(p.position[i] - q) - p.radius[i]);
    if (const double d = tms::norm(p.position[i] - q); d < dc) dc = d, Tc = p.temperature[i];
  }
  const tms::TemperatureSums t = tms::temperature_sums(sim);
  REQUIRE(no > 0);
  CHECK(t.outer == no);
  CHECK(t.mean == tms_test::rel(ts / ws).epsilon(1e-13));
  CHECK(t.outer_mean == tms_test::rel(so / static_cast<double>(no)).epsilon(1e-13));
  CHECK(t.outer_mean != tms_test::rel(t.mean).epsilon(1e-6));  // the field has a gradient: the sums differ
  CHECK(tms::nearest_surface_distance(sim, q) == dmin);
  CHECK(tms::nearest_particle_temperature(sim, q) == Tc);
}

TEST_CASE_TEMPLATE("particle_sums: the sample's size of 20,000 particles, with and without ties, equals the host's", B,
                   TMS_TEST_BACKENDS) {
  // Large enough that the selection bisects and compacts (more than 4096 candidates at first); the
  // lattice puts whole layers at the same height, so the k highest are ties.
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-9;
  const auto law = tms::HertzMindlin::make(1e8, 0.3, 0.5, 0.5);
  const double R = 1e-6;
  tms::ParticleSet grid;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 13; ++k) grid.add({3 * R * i, 3 * R * j, 3 * R * k}, R);
  for (const tms::ParticleSet& ps : {tms_test::random_cloud(20000, R, 11, 0.1), grid}) {
    tms::Simulation<B, tms::HertzMindlin> sim(B{}, ps, law, {}, cfg);
    const tms::SampleDimensions host = tms::sample_dimensions(sim.particles()), dev = tms::sample_dimensions(sim);
    REQUIRE(ps.size() > 4 * 4096);
    CHECK(dev.height == host.height);
    CHECK(dev.diameter == tms_test::rel(host.diameter).epsilon(1e-13));
    CHECK(dev.diameter > 0.5 * host.height);
  }
}
