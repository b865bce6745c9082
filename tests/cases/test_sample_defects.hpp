// Defects (MODEL.md 6): randomly placed pores remove exactly the particles whose centres they hold,
// about packing fraction x pore volume of solid, and lie inside the container without overlapping.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <cmath>
#include <cstddef>
#include <numbers>
#include <set>
#include <tuple>
#include <vector>

#include "test_sample_packing.hpp"
#include "tms/sample/defects.hpp"

TEST_CASE_TEMPLATE("defects: pores remove the particles inside them and about phi x their volume", B,
                   TMS_TEST_BACKENDS) {
  const auto& g = tms_test_green::cylinder_4000<B>();
  tms::ParticleSet p = g.particles;
  const double R0 = g.spec.radius;

  tms::DefectSpec spec;
  spec.container = g.spec.container;
  spec.count = 4;
  spec.min_radius = 5 * R0;  // pores of 5 to 7 particle radii hold about 80 to 210 particles each
  spec.max_radius = 7 * R0;
  spec.seed = 11;
  const tms::DefectReport rep = tms::add_defects(p, spec);
  REQUIRE(rep.pores.size() == 4);

  // pores inside the container, not overlapping each other, radii in range
  for (std::size_t k = 0; k < rep.pores.size(); ++k) {
    const tms::Pore& a = rep.pores[k];
    CHECK(a.radius >= spec.min_radius);
    CHECK(a.radius <= spec.max_radius);
    CHECK(spec.container.contains(a.centre, a.radius));
    for (std::size_t l = 0; l < k; ++l) CHECK(tms::norm(a.centre - rep.pores[l].centre) >= a.radius + rep.pores[l].radius);
  }

  // exactly the particles with their centre in a pore are gone, in order, the others untouched
  const auto key = [](const tms::Vec3& x) { return std::make_tuple(x.x, x.y, x.z); };
  std::set<std::tuple<double, double, double>> kept;
  for (const auto& x : p.position) kept.insert(key(x));
  std::size_t removed = 0, k = 0;
  double removed_volume = 0;
  bool order_kept = true;
  for (std::size_t i = 0; i < g.particles.size(); ++i) {
    const tms::Vec3 x = g.particles.position[i];
    bool inside = false;
    for (const tms::Pore& q : rep.pores) inside = inside || tms::norm(x - q.centre) < q.radius;
    const bool gone = kept.count(key(x)) == 0;
    CHECK(gone == inside);
    if (gone) {
      ++removed;
      const double r = g.particles.radius[i];
      removed_volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    } else {
      order_kept = order_kept && k < p.size() && p.position[k] == x;
      ++k;
    }
  }
  CHECK(order_kept);
  CHECK(removed == rep.removed);
  CHECK(p.size() == g.particles.size() - removed);
  CHECK(p.radius.size() == p.size());
  CHECK(p.flags.size() == p.size());
  CHECK(rep.removed_volume == tms_test::rel(removed_volume).epsilon(1e-12));
  CHECK(rep.porosity_added == tms_test::rel(removed_volume / spec.container.volume()).epsilon(1e-12));

  // the removed solid volume is the packing fraction times the pores' volume, within 12 % (the pore
  // surfaces cut particles, which go by their centres: the error shrinks with the pore radius)
  double pore_volume = 0;
  for (const tms::Pore& q : rep.pores) pore_volume += 4.0 / 3.0 * std::numbers::pi * std::pow(q.radius, 3);
  CHECK(rep.pore_volume == tms_test::rel(pore_volume).epsilon(1e-12));
  INFO("removed " << removed << " particles, volume " << removed_volume << " vs phi V_pores " << 0.62 * pore_volume);
  CHECK(removed_volume == tms_test::rel(0.62 * pore_volume).epsilon(0.12));

  // the particles around a pore are flagged, the others not
  std::size_t flagged = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    bool near = false;
    for (const tms::Pore& q : rep.pores) near = near || tms::norm(p.position[i] - q.centre) < q.radius + 2 * p.radius[i];
    CHECK(((p.flags[i] & tms::flag::defect) != 0) == near);
    flagged += near;
  }
  CHECK(flagged == rep.flagged);
  CHECK(flagged > 0);

  // the same seed places the same pores; impossible requests are refused
  CHECK(tms::place_pores(spec)[2].centre == rep.pores[2].centre);
  spec.count = 200;  // 200 pores of 5 R0 cannot fit without overlap
  spec.max_attempts = 2000;
  CHECK_THROWS_AS(tms::place_pores(spec), std::runtime_error);
  spec.allow_overlap = true;
  CHECK(tms::place_pores(spec).size() == 200);
  spec.max_radius = 1.0;  // larger than the container
  CHECK_THROWS_AS(tms::place_pores(spec), std::invalid_argument);
}
