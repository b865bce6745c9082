// The paper's observables (tms/analysis/{density,necks,shrinkage,profiles}.hpp) on configurations with
// known answers: a lattice's coordination number, closed-form lens volumes, a uniformly scaled sample's
// shrinkage and density, probe averages of a linear temperature field.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <vector>

#include <tms/analysis/density.hpp>
#include <tms/analysis/necks.hpp>
#include <tms/analysis/profiles.hpp>
#include <tms/analysis/shrinkage.hpp>

namespace tms_test_obs {

struct Rec {
  int i, j;
  double overlap;
};

// Simple cubic lattice of spheres of radius R at spacing a (< 2R: overlapping) filling a cylinder of
// radius rc, height h, centred at the origin; contacts are the nearest-neighbour pairs.
inline void lattice(double R, double a, double rc, double h, tms::ParticleSet& p, std::vector<Rec>& contacts) {
  const int m = static_cast<int>(std::ceil(std::max(rc, h) / a)) + 1;
  std::vector<std::vector<std::vector<int>>> id(2 * m + 1, std::vector<std::vector<int>>(2 * m + 1, std::vector<int>(2 * m + 1, -1)));
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -m; k <= m; ++k) {
        const tms::Vec3 x{i * a, j * a, k * a};
        if (std::hypot(x.x, x.y) > rc || std::abs(x.z) > 0.5 * h) continue;
        id[i + m][j + m][k + m] = static_cast<int>(p.size());
        p.add(x, R, {}, {}, 300);
      }
  for (int i = -m; i <= m; ++i)
    for (int j = -m; j <= m; ++j)
      for (int k = -m; k <= m; ++k) {
        const int s = id[i + m][j + m][k + m];
        if (s < 0) continue;
        const int nb[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (const auto& d : nb) {
          const int I = i + d[0] + m, J = j + d[1] + m, K = k + d[2] + m;
          if (I > 2 * m || J > 2 * m || K > 2 * m) continue;
          const int t = id[I][J][K];
          if (t >= 0) contacts.push_back({s, t, 2 * R - a});
        }
      }
}

}  // namespace tms_test_obs

TEST_CASE("observables: coordination and neck size of a lattice") {
  tms::ParticleSet p;
  std::vector<tms_test_obs::Rec> c;
  const double R = 1e-7, a = 1.97e-7;
  tms_test_obs::lattice(R, a, 2e-6, 2e-6, p, c);
  const auto z = tms::coordination_numbers(p.size(), c);
  // an interior particle of a simple cubic lattice has 6 neighbours
  std::size_t interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.position[i].x, p.position[i].y) < 1.5e-6 && std::abs(p.position[i].z) < 0.7e-6) {
      CHECK(z[i] == 6);
      ++interior;
    }
  CHECK(interior > 100);
  const auto s = tms::neck_statistics(p, c);
  // r_c/R = sqrt(4 R* delta)/(2 R*) with R* = R/2: sqrt(2 R delta)/R
  const double expected = std::sqrt(2 * R * (2 * R - a)) / R;
  CHECK(s.mean_neck_ratio == tms_test::rel(expected).epsilon(1e-12));
  CHECK(s.mean_coordination == tms_test::rel(2.0 * c.size() / p.size()));
  const auto h = tms::neck_histogram(p, c, 10);
  CHECK(h[static_cast<std::size_t>(expected * 10)] == c.size());
  // Coble-type density: rho_0 / (1 - delta/(2R))^3 for equal spheres
  CHECK(tms::neck_relative_density(0.5, s.mean_neck_ratio_squared) ==
        tms_test::rel(0.5 / std::pow(1 - (2 * R - a) / (2 * R), 3)).epsilon(1e-12));
}

TEST_CASE("observables: lens volumes and local solid fraction have their closed forms") {
  const double R = 1e-7, pi = std::numbers::pi;
  // cap of height h on each side: lens = 2 pi h^2 (3R - h)/3, h = delta/2
  const double delta = 0.2 * R, hcap = 0.5 * delta;
  CHECK(tms::lens_volume(R, R, delta) == tms_test::rel(2 * pi * hcap * hcap * (3 * R - hcap) / 3).epsilon(1e-12));
  CHECK(tms::sphere_intersection_volume(R, 3 * R, 0.5 * R) == tms_test::rel(tms::sphere_volume(R)));
  CHECK(tms::sphere_intersection_volume(R, R, 2.5 * R) == 0.0);
  // two overlapping spheres wholly inside a probe: solid = 2 V - lens
  tms::ParticleSet p;
  p.add({-0.9 * R, 0, 0}, R);
  p.add({0.9 * R, 0, 0}, R);
  std::vector<tms_test_obs::Rec> c{{0, 1, 0.2 * R}};
  const double probe = 5 * R;
  CHECK(tms::local_solid_fraction(p, c, {0, 0, 0}, probe) ==
        tms_test::rel((2 * tms::sphere_volume(R) - tms::lens_volume(R, R, 0.2 * R)) / tms::sphere_volume(probe)).epsilon(1e-12));
  CHECK(tms::solid_volume(p, c) == tms_test::rel(2 * tms::sphere_volume(R) - tms::lens_volume(R, R, 0.2 * R)));
  // a big probe in a lattice at touching spacing 2R: the simple cubic fraction pi/6
  tms::ParticleSet q;
  std::vector<tms_test_obs::Rec> cq;
  tms_test_obs::lattice(R, 2 * R, 3e-6, 6e-6, q, cq);
  CHECK(tms::local_solid_fraction(q, cq, {0, 0, 0}, 2e-6) == tms_test::rel(pi / 6).epsilon(0.01));
}

TEST_CASE("observables: a uniformly scaled sample shrinks and densifies by the scale factor") {
  tms::ParticleSet p;
  std::vector<tms_test_obs::Rec> c;
  const double R = 1e-7;
  tms_test_obs::lattice(R, 1.97e-7, 1.5e-6, 3e-6, p, c);
  const tms::SampleDimensions d0 = tms::sample_dimensions(p);
  const double s = 0.9;
  tms::ParticleSet q = p;
  for (auto& x : q.position) x = s * x;  // centres scaled about the centroid (the origin), radii kept
  const tms::SampleDimensions d1 = tms::sample_dimensions(q);
  // every averaged centre distance scales by s; the envelope adds one radius
  CHECK(d1.diameter == tms_test::rel(s * (d0.diameter - 2 * R) + 2 * R).epsilon(1e-12));
  CHECK(d1.height == tms_test::rel(s * (d0.height - 2 * R) + 2 * R).epsilon(1e-12));
  const double Sr = tms::radial_shrinkage(d0, d1);
  CHECK(Sr == tms_test::rel((d0.diameter - d1.diameter) / d0.diameter));
  CHECK(tms::axial_shrinkage(d0, d1) == tms_test::rel((d0.height - d1.height) / d0.height));
  const double rho = tms::bulk_relative_density(0.6, d0.volume, d1.volume);
  CHECK(rho == tms_test::rel(0.6 / ((1 - Sr) * (1 - Sr) * (1 - tms::axial_shrinkage(d0, d1)))).epsilon(1e-12));
  CHECK(std::abs(d0.centre.x) < 1e-20);
}

TEST_CASE("observables: probe averages of a known temperature field") {
  tms::ParticleSet p;
  std::vector<tms_test_obs::Rec> c;
  const double R = 1e-7;
  const double a = 1.97e-7;
  tms_test_obs::lattice(R, a, 1.2e-6, 1.2e-6, p, c);
  // T = 1000 + g x: linear, and the lattice is symmetric about each probe centre on a lattice point
  const double grad = 1e8;
  for (std::size_t i = 0; i < p.size(); ++i) p.temperature[i] = 1000 + grad * p.position[i].x;
  for (double x0 : {0.0, a, -2 * a})
    CHECK(tms::probe_average(p, p.temperature, {x0, 0, 0}, 3.5e-7) == tms_test::rel(1000 + grad * x0).epsilon(1e-12));
  // the profile: probes along x at mid-height, normalised -1..1, temperatures rising with x
  const tms::SampleDimensions d = tms::sample_dimensions(p);
  const auto prof = tms::radial_profile(p, c, d, 5);
  REQUIRE(prof.size() == 5);
  CHECK(prof.front().distance == tms_test::rel(-1));
  CHECK(prof.back().distance == tms_test::rel(1));
  CHECK(prof[2].temperature == tms_test::rel(1000).epsilon(1e-9));
  for (std::size_t k = 1; k < 5; ++k) CHECK(prof[k].temperature > prof[k - 1].temperature);
  CHECK(prof[2].coordination == tms_test::rel(6.0).epsilon(0.2));
}

TEST_CASE("observables: the sample's size is the mean of the k most extreme particles, exactly") {
  // A reference written the plain way (sort every value, sum the k largest from the top) against the
  // streaming selection of sample_dimensions: the same bits, on a cylinder of 20,000 random particles.
  tms::ParticleSet p;
  std::uint64_t state = 12345;
  auto uniform = [&] {  // a fixed LCG, so the test does not depend on the library's generator
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53 * 2.0 - 1.0;
  };
  while (p.size() < 20000) {
    const double x = uniform(), y = uniform(), z = uniform();
    if (x * x + y * y <= 1) p.add({x * 1e-5, y * 1e-5, z * 1e-5}, 1e-7 * (1.0 + 0.2 * uniform()));
  }
  p.complete();
  auto mean_of_largest = [](std::vector<double> v, std::size_t k) {
    std::sort(v.begin(), v.end(), std::greater<double>());
    double s = 0;
    for (std::size_t i = 0; i < k; ++i) s += v[i];
    return s / static_cast<double>(k);
  };
  const std::size_t n = p.size(), k = tms::extreme_count(n);
  double cx = 0, cy = 0, zlo = p.position[0].z, zhi = zlo;
  std::vector<double> top, bottom, ring;
  for (std::size_t i = 0; i < n; ++i) {
    cx += p.position[i].x, cy += p.position[i].y;
    zlo = std::min(zlo, p.position[i].z), zhi = std::max(zhi, p.position[i].z);
    top.push_back(p.position[i].z + p.radius[i]);
    bottom.push_back(-(p.position[i].z - p.radius[i]));
  }
  cx /= static_cast<double>(n), cy /= static_cast<double>(n);
  const double zmid = 0.5 * (zlo + zhi), half = 0.1 * (zhi - zlo);
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(p.position[i].z - zmid) <= half)
      ring.push_back(std::hypot(p.position[i].x - cx, p.position[i].y - cy) + p.radius[i]);
  const tms::SampleDimensions d = tms::sample_dimensions(p);
  CHECK(d.height == mean_of_largest(top, k) + mean_of_largest(bottom, k));
  CHECK(d.diameter == 2.0 * mean_of_largest(ring, tms::extreme_count(ring.size())));
  CHECK(ring.size() > 1000);
  CHECK(d.diameter == tms_test::rel(2e-5).epsilon(0.02));
}
