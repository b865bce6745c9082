// The contact observables reduced on the backend (tms/analysis/contact_sums.hpp) against the host
// functions over the downloaded contact list (necks.hpp, density.hpp, regime.hpp), on a TMS firing
// with both regimes present.
#pragma once

#include <doctest/doctest.h>

#include <cmath>

#include <tms/analysis/contact_sums.hpp>
#include <tms/analysis/density.hpp>
#include <tms/analysis/necks.hpp>
#include <tms/analysis/shrinkage.hpp>
#include <tms/backend/openmp.hpp>  // after the library headers on purpose: the order must not matter

#include "cases/test_core_schedule.hpp"  // green_body_across_t_min

TEST_CASE_TEMPLATE("contact_sums: backend reductions equal the host observables of the contact list", B,
                   TMS_TEST_BACKENDS) {
  using Law = tms::TmsContact<>;
  const Law::Params law = Law::make();
  const tms::ParticleSet green = tms_test_schedule::green_body_across_t_min<B>(law.selector.minimum_temperature);
  tms::SimulationConfig cfg;
  cfg.time_step = 1e-3;
  cfg.mass_scale = 1.8e19;
  tms::Simulation<B, Law> sim(B{}, green, law, {}, cfg);
  sim.run(300);
  const tms::ParticleSet p = sim.particles();
  const auto recs = sim.contacts();
  const tms::ContactSums cs = tms::contact_sums(sim);
  const tms::NeckStatistics host = tms::neck_statistics(p, recs), dev = cs.necks();
  REQUIRE(host.contacts > 1000);
  CHECK(dev.contacts == host.contacts);
  CHECK(dev.particles == host.particles);
  CHECK(dev.mean_coordination == host.mean_coordination);
  CHECK(dev.mean_neck_ratio == doctest::Approx(host.mean_neck_ratio).epsilon(1e-12));
  CHECK(dev.mean_neck_ratio_squared == doctest::Approx(host.mean_neck_ratio_squared).epsilon(1e-12));
  const tms::RegimeCounts rh = tms::count_regimes(recs);
  CHECK(cs.regimes.elastic == rh.elastic);
  CHECK(cs.regimes.sintering == rh.sintering);
  CHECK(cs.regimes.sintering_repulsion == rh.sintering_repulsion);
  CHECK(rh.elastic > 0);
  CHECK(rh.sintering > 0);
  const tms::SampleDimensions d = tms::sample_dimensions(p);
  const double probe = 0.3 * d.diameter;
  const double local = tms::local_solid_fraction(p, tms::probe_lens_volume(sim, d.centre, probe), d.centre, probe);
  CHECK(local == doctest::Approx(tms::local_solid_fraction(p, recs, d.centre, probe)).epsilon(1e-12));
  CHECK(local > 0.5);
  CHECK(local < 0.8);
}
