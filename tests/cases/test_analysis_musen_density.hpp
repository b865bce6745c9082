// MUSEN's density definition (tms/analysis/musen_density.hpp) against closed forms: a sphere half in the
// analysis sphere (5/16 of it), overlapping particles counted whole (so the density passes 1 where
// local_solid_fraction does not), a simple cubic lattice (4 pi R^3 / (3 a^3), its lenses counted twice,
// against local_solid_fraction's single count), uniform compaction (the density scales as s^-3), the
// package generator's packing density, and the backend reduction against the host function.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <tms/analysis/density.hpp>
#include <tms/analysis/musen_density.hpp>
#include <tms/analysis/shrinkage.hpp>

#include "cases/test_analysis_contact_sums.hpp"  // FiredBody

namespace tms_test_musen {
struct Rec {
  int i, j;
  double overlap;
};
// Simple cubic lattice, spacing a, spheres of radius R (2R > a: overlapping), every site within
// `extent` of `origin`, each shifted by `shift`; contacts: the nearest-neighbour pairs.
inline void lattice(double R, double a, double extent, const tms::Vec3& shift, tms::ParticleSet& p, std::vector<Rec>& recs) {
  const int m = static_cast<int>(extent / a) + 1, w = 2 * m + 1;
  std::vector<int> id(static_cast<std::size_t>(w) * w * w, -1);
  auto at = [&](int i, int j, int k) -> int& { return id[(static_cast<std::size_t>(i + m) * w + (j + m)) * w + (k + m)]; };
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -m; k <= m; ++k) {
        const tms::Vec3 x{i * a, j * a, k * a};
        if (tms::norm(x) > extent) continue;
        at(i, j, k) = static_cast<int>(p.size());
        p.add(x + shift, R, {}, {}, 300);
      }
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -m; k <= m; ++k) {
        const int s = at(i, j, k);
        if (s < 0) continue;
        if (i < m && at(i + 1, j, k) >= 0) recs.push_back({s, at(i + 1, j, k), 2 * R - a});
        if (j < m && at(i, j + 1, k) >= 0) recs.push_back({s, at(i, j + 1, k), 2 * R - a});
        if (k < m && at(i, j, k + 1) >= 0) recs.push_back({s, at(i, j, k + 1), 2 * R - a});
      }
}
}  // namespace tms_test_musen

TEST_CASE("musen density: single spheres and overlapping pairs, exactly") {
  const double P = 1e-6;  // the analysis sphere's radius
  const tms::Vec3 c{1e-6, -2e-6, 3e-7};
  tms::ParticleSet p;
  // a sphere of the analysis sphere's radius centred on its surface: 5/12 pi P^3 inside, 5/16 of it
  p.add(c + tms::Vec3{P, 0, 0}, P, {}, {}, 300);
  CHECK(tms::musen_solid_fraction(p, c, P) == tms_test::rel(5.0 / 16.0).epsilon(1e-13));
  CHECK(tms::musen_porosity(tms::musen_solid_fraction(p, c, P)) == tms_test::rel(11.0 / 16.0).epsilon(1e-13));
  // two spheres of 0.4 P wholly inside, overlapping by 0.2 P: each counted whole, the lens twice
  tms::ParticleSet q;
  q.add(c + tms::Vec3{-0.3 * P, 0, 0}, 0.4 * P, {}, {}, 300);
  q.add(c + tms::Vec3{0.3 * P, 0, 0}, 0.4 * P, {}, {}, 300);
  const double musen = tms::musen_solid_fraction(q, c, P);
  CHECK(musen == tms_test::rel(2 * 0.4 * 0.4 * 0.4).epsilon(1e-13));
  const std::vector<tms_test_musen::Rec> pair{{0, 1, 0.2 * P}};
  const double lens = tms::lens_volume(0.4 * P, 0.4 * P, 0.2 * P);
  // the closed-form lens of two equal spheres, two caps of height s/2: pi s^2 (6 r - s) / 12, s the overlap
  CHECK(lens == tms_test::rel(std::numbers::pi * 0.04 * P * P * (2.4 * P - 0.2 * P) / 12).epsilon(1e-13));
  CHECK(musen - tms::local_solid_fraction(q, pair, c, P) == tms_test::rel(lens / tms::sphere_volume(P)).epsilon(1e-10));
  // two spheres of 0.85 P, 0.2 P apart, wholly inside: MUSEN's density passes 1 (2 * 0.85^3 = 1.22825); the
  // solid fraction takes their lens (overlap s = 1.5 P) once: 1.22825 - s^2 (6 r - s) / (16 P^3) = 0.722
  tms::ParticleSet t;
  t.add(c + tms::Vec3{0, 0, -0.1 * P}, 0.85 * P, {}, {}, 300);
  t.add(c + tms::Vec3{0, 0, 0.1 * P}, 0.85 * P, {}, {}, 300);
  const std::vector<tms_test_musen::Rec> deep{{0, 1, 1.5 * P}};
  CHECK(tms::musen_solid_fraction(t, c, P) == tms_test::rel(1.22825).epsilon(1e-12));
  CHECK(tms::local_solid_fraction(t, deep, c, P) == tms_test::rel(0.722).epsilon(1e-12));
  // nothing reaches the analysis sphere
  CHECK(tms::musen_solid_fraction(p, c + tms::Vec3{5 * P, 0, 0}, P) == 0.0);
  CHECK_THROWS_AS(tms::musen_solid_fraction(p, c, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(tms::musen_solid_fraction(p, c, -1.0), std::invalid_argument);
}

TEST_CASE("musen density: a simple cubic lattice counts its lenses twice, and scales as s^-3 under compaction") {
  const double R = 1e-7, a = 1.9e-7, P = 8 * a;  // overlap 0.1 R on every nearest-neighbour contact
  const tms::Vec3 off{0.3 * a, 0.17 * a, 0.41 * a};  // the analysis sphere's centre, off every symmetry point
  tms::ParticleSet p;
  std::vector<tms_test_musen::Rec> recs;
  tms_test_musen::lattice(R, a, P + 3 * a, {}, p, recs);
  const double sphere = tms::sphere_volume(R), lens = tms::lens_volume(R, R, 2 * R - a);
  const double musen_exact = sphere / (a * a * a);             // one sphere per cell, lenses in it twice
  const double solid_exact = (sphere - 3 * lens) / (a * a * a);  // three contacts per cell, each lens once
  const double musen = tms::musen_solid_fraction(p, off, P);
  // the analysis sphere's boundary cuts the lattice: within 0.2 % at P = 8 a (0.1 % measured)
  CHECK(musen == tms_test::rel(musen_exact).epsilon(2e-3));
  CHECK(tms::local_solid_fraction(p, recs, off, P) == tms_test::rel(solid_exact).epsilon(2e-3));
  CHECK(musen > tms::local_solid_fraction(p, recs, off, P));
  // a uniform compaction by s (centres s times closer, radii kept): the number of particles per volume
  // grows as s^-3, and so does MUSEN's density, as the bulk density rho_0 V_0 / V does
  const double s = 0.97;
  tms::ParticleSet q;
  std::vector<tms_test_musen::Rec> qr;
  tms_test_musen::lattice(R, s * a, P + 3 * a, {}, q, qr);
  CHECK(tms::musen_solid_fraction(q, off * s, P) == tms_test::rel(musen_exact / (s * s * s)).epsilon(2e-3));
  CHECK(tms::musen_solid_fraction(q, off * s, P) / musen == tms_test::rel(1 / (s * s * s)).epsilon(2e-3));
  // the package generator's packing density: the lattice's spheres over a cube of n^3 cells
  tms::ParticleSet cube;
  const int n = 5;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) cube.add({(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, R, {}, {}, 300);
  CHECK(tms::musen_packing_density(cube, n * n * n * a * a * a) == tms_test::rel(musen_exact).epsilon(1e-13));
  CHECK_THROWS_AS(tms::musen_packing_density(cube, 0.0), std::invalid_argument);
}

TEST_CASE_TEMPLATE("musen density: the backend reduction equals the host function", B, TMS_TEST_BACKENDS) {
  tms_test_sums::FiredBody<B> body;
  const auto& sim = body.sim;
  const tms::ParticleSet p = sim.particles();
  const auto recs = sim.contacts();
  const tms::SampleDimensions d = tms::sample_dimensions(p);
  for (const double probe : {2.0 * p.radius[0], 0.25 * d.diameter}) {
    const double dev = tms::musen_solid_fraction(sim, d.centre, probe), host = tms::musen_solid_fraction(p, d.centre, probe);
    CHECK(dev == tms_test::rel(host).epsilon(1e-12));
    // the lenses counted twice: above the solid fraction by the lens volume in the probe
    CHECK(dev > tms::local_solid_fraction(p, recs, d.centre, probe));
  }
  CHECK_THROWS_AS(tms::musen_solid_fraction(sim, d.centre, 0.0), std::invalid_argument);
}
