// Outer-layer selection (MODEL.md 6, paper eq. 23): count N_outer = A_sample / (pi R0^2), side and
// base shares in the ratio of their areas, the farthest particles first; and the shell alternative.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>
#include <stdexcept>

#include "tms/core/particles.hpp"
#include "tms/sample/outer_layer.hpp"

namespace tms_test_thermal {

// Points spread uniformly in a cylinder (a deterministic LCG; geometry only, no contacts needed).
inline tms::ParticleSet random_cylinder(std::size_t n, double cylinder_radius, double height, double particle_radius,
                                        std::uint64_t seed = 12345) {
  tms::ParticleSet p;
  auto uniform = [&seed]() {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) * (1.0 / 9007199254740992.0);
  };
  const double inner = cylinder_radius - particle_radius;
  while (p.size() < n) {
    const double x = (2 * uniform() - 1) * inner, y = (2 * uniform() - 1) * inner;
    if (x * x + y * y > inner * inner) continue;
    p.add({x, y, particle_radius + uniform() * (height - 2 * particle_radius)}, particle_radius);
  }
  return p;
}

}  // namespace tms_test_thermal

TEST_CASE("outer layer: N_outer = A_sample / (pi R0^2), shares follow the areas, farthest first") {
  SUBCASE("the paper's count: 72,600 for the 22 um cylinder with R0 = 0.1 um") {
    const tms::Cylinder paper{{0, 0, 11e-6}, 11e-6, 22e-6};
    CHECK(tms::outer_layer_count(paper, 0.1e-6) == 72600);
    CHECK(paper.side_area() / paper.surface_area() == tms_test::rel(2.0 / 3.0));
  }
  SUBCASE("random packings: height = diameter (2/3 side) and a flat disc") {
    for (double height_over_radius : {2.0, 0.8}) {
      CAPTURE(height_over_radius);
      const double R0 = 0.1e-6, R = 1.015 * R0, rc = 3e-6, h = height_over_radius * rc;
      auto p = tms_test_thermal::random_cylinder(20000, rc, h, R);
      p.flags[7] = tms::flag::outer | tms::flag::fixed;  // stale outer flag: must be cleared if not chosen
      const tms::Cylinder cyl = tms::bounding_cylinder(p);
      CHECK(cyl.radius == tms_test::rel(rc).epsilon(1e-2));
      CHECK(cyl.centre.z == tms_test::rel(0.5 * h).epsilon(1e-2));
      const auto rep = tms::mark_outer_layer(p, cyl, R0);

      const std::size_t expected = tms::outer_layer_count(cyl, R0);
      CHECK(expected == std::llround(cyl.surface_area() / (3.14159265358979323846 * R0 * R0)));
      std::size_t flagged = 0;
      for (unsigned f : p.flags) flagged += (f & tms::flag::outer) != 0;
      CHECK(rep.target == expected);
      CHECK(rep.outer == expected);
      CHECK(flagged == expected);
      CHECK(rep.side + rep.base - rep.both == rep.outer);
      CHECK(rep.both > 0);  // the rims belong to both lists
      // side : base draws in the ratio of the areas, to one particle
      const double share = cyl.side_area() / cyl.surface_area();
      CHECK(std::abs(static_cast<double>(rep.side) - share * static_cast<double>(rep.side + rep.base)) <= 1.0);
      CHECK((p.flags[7] & tms::flag::fixed) != 0);  // other flags survive

      // farthest first: the side set is the rep.side particles farthest from the axis, the base set the
      // rep.base farthest from the mid-plane; nothing else is flagged. The two layers come out about
      // equally thick, which is the point of splitting by area.
      std::vector<double> axis(p.size()), plane(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) {
        axis[i] = std::hypot(p.position[i].x - cyl.centre.x, p.position[i].y - cyl.centre.y);
        plane[i] = std::abs(p.position[i].z - cyl.centre.z);
      }
      auto kth_largest = [](std::vector<double> v, std::size_t k) {
        std::nth_element(v.begin(), v.begin() + (k - 1), v.end(), std::greater<double>());
        return v[k - 1];
      };
      const double axis_cut = kth_largest(axis, rep.side), plane_cut = kth_largest(plane, rep.base);
      std::size_t mismatched = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        mismatched += ((p.flags[i] & tms::flag::outer) != 0) != (axis[i] >= axis_cut || plane[i] >= plane_cut);
      CHECK(mismatched == 0);
      const double side_thickness = cyl.radius - axis_cut, base_thickness = 0.5 * cyl.height - plane_cut;
      CHECK(side_thickness == tms_test::rel(base_thickness).epsilon(0.15));
    }
  }
  SUBCASE("validation") {
    auto p = tms_test_thermal::random_cylinder(100, 3e-6, 6e-6, 1e-7);
    const tms::Cylinder cyl = tms::bounding_cylinder(p);
    CHECK_THROWS_AS(tms::mark_outer_layer(p, cyl, 1e-8), std::invalid_argument);  // N_outer > N
    CHECK_THROWS_AS(tms::mark_outer_layer(p, cyl, 0.0), std::invalid_argument);
  }
}

TEST_CASE("outer layer: the shell alternative flags every particle within one diameter of the surface") {
  const double R = 1e-7;
  // simple cubic lattice of 10 x 10 x 10 spheres in touch: the shell is the outermost lattice layer
  tms::ParticleSet p;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) p.add({(2 * i - 9) * R, (2 * j - 9) * R, (2 * k + 1) * R}, R);
  const tms::Cylinder cyl{{0, 0, 10 * R}, 10 * R, 20 * R};
  const auto rep = tms::mark_surface_shell(p, cyl);
  std::size_t expected_base = 2 * 100, expected_outer = 0, expected_side = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double a = std::hypot(p.position[i].x, p.position[i].y);
    const bool side = 10 * R - a <= 2 * R, base = p.position[i].z < 2 * R || p.position[i].z > 18 * R;
    expected_side += side;
    expected_outer += side || base;
    CHECK(((p.flags[i] & tms::flag::outer) != 0) == (side || base));
  }
  CHECK(rep.base == expected_base);
  CHECK(rep.side == expected_side);
  CHECK(rep.outer == expected_outer);
  CHECK(rep.outer < p.size());
}
