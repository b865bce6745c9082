// Green bodies (MODEL.md 6): the force-biased packing in a cylinder reaches the paper's numbers after
// the 1.5 % radius scaling (packing fraction 0.62, mean coordination about 6, largest overlap 1.48 % of
// the diameter), is isotropic, stays inside its container, and is reproducible for a seed.
#pragma once

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <tms/backend/openmp.hpp>

#include "tms/analysis/coordination.hpp"
#include "tms/analysis/fabric.hpp"
#include "tms/analysis/density.hpp"
#include "tms/sample/packing.hpp"

namespace tms_test_green {

struct GreenBody {
  tms::PackingSpec spec;
  tms::PackingReport report;
  tms::ParticleSet particles;
};

// The paper's green body at CI size: 4000 particles of radius 0.1 um in a cylinder with height =
// diameter (18.9 diameters), packing fraction 0.62 after scaling by 1.015. Made once per backend.
template <class B>
const GreenBody& cylinder_4000() {
  static const GreenBody body = [] {
    GreenBody g;
    g.spec.radius = 1e-7;
    g.spec.container = tms::cylinder_for(4000, g.spec.radius);
    g.particles = tms::generate_packing(B{}, g.spec, &g.report);
    return g;
  }();
  return body;
}

inline double sphere_volume(const tms::ParticleSet& p) {
  double v = 0;
  for (double r : p.radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return v;
}

inline bool all_inside(const tms::ParticleSet& p, const tms::Container& c) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!c.contains(p.position[i], p.radius[i], 1e-12 * p.radius[i])) return false;
  return true;
}

}  // namespace tms_test_green

TEST_CASE_TEMPLATE("packing: cylinder green body has the paper's packing fraction, coordination and overlap", B,
                   TMS_TEST_BACKENDS) {
  const auto& g = tms_test_green::cylinder_4000<B>();
  const tms::ParticleSet& p = g.particles;
  REQUIRE(p.size() == 4000);
  CHECK(g.report.particles == 4000);
  for (double r : p.radius) REQUIRE(r == tms_test::rel(1.015e-7).epsilon(1e-14));  // scaled by 1.015

  // packing fraction after scaling: sum of sphere volumes / cylinder volume, within 0.01 of 0.62
  const double phi = tms_test_green::sphere_volume(p) / g.spec.container.volume();
  CHECK(std::abs(phi - 0.62) < 0.01);
  CHECK(g.report.packing_fraction == tms_test::rel(phi).epsilon(1e-12));

  // every particle (scaled) inside the cylinder
  CHECK(tms_test_green::all_inside(p, g.spec.container));

  // largest overlap: below 1e-4 (R_i + R_j) before scaling, so (0.015 + 1e-4) / 1.015 = 1.49 % after;
  // the paper reports 1.48 % of the diameter
  CHECK(g.report.max_overlap < 1e-4);
  const tms::CoordinationReport z = tms::coordination(p);
  INFO("max overlap / diameter = " << z.max_overlap_ratio << ", Z = " << z.mean << ", Z without rattlers = "
                                   << z.mean_without_rattlers << " (" << z.rattlers << " rattlers)");
  CHECK(z.max_overlap_ratio > 0.0140);
  CHECK(z.max_overlap_ratio < 0.0150);
  CHECK(g.report.max_overlap_scaled == tms_test::rel(z.max_overlap_ratio).epsilon(1e-9));

  // mean coordination number about 6 (paper): over all particles (rattlers and wall particles
  // included), and without the rattlers (fewer than 2 contacts, removed iteratively)
  CHECK(std::abs(z.mean - 6.0) < 0.5);
  CHECK(std::abs(z.mean_without_rattlers - 6.0) < 0.5);
  CHECK(z.rattlers < p.size() / 50);  // a loose but connected body: under 2 % hang free

  // isotropy: the contact normals have no preferred direction (eigenvalues within 5 % of 1/3)
  const tms::FabricTensor f = tms::fabric_tensor(p);
  INFO("fabric eigenvalues " << f.eigenvalues[0] << " " << f.eigenvalues[1] << " " << f.eigenvalues[2]);
  CHECK(f.tensor.trace() == tms_test::rel(1.0).epsilon(1e-12));
  CHECK(f.anisotropy() < 0.05);
  CHECK(f.contacts == z.contacts);
}

TEST_CASE_TEMPLATE("packing: same seed, same packing; another seed, another packing", B, TMS_TEST_BACKENDS) {
  tms::PackingSpec spec;
  spec.radius = 1e-7;
  spec.packing_fraction = 0.55;  // quick to relax; the physics is checked above
  spec.container = tms::Container::box({0, 0, 0}, {2.4e-6, 2.0e-6, 1.6e-6});
  tms::PackingReport ra, rb, rc;
  const tms::ParticleSet a = tms::generate_packing(B{}, spec, &ra);
  const tms::ParticleSet b = tms::generate_packing(B{}, spec, &rb);
  spec.seed = 2;
  const tms::ParticleSet c = tms::generate_packing(B{}, spec, &rc);
  REQUIRE(a.size() > 500);
  REQUIRE(a.size() == b.size());
  CHECK(a.position == b.position);  // bit for bit
  CHECK(a.radius == b.radius);
  CHECK(ra.iterations == rb.iterations);
  REQUIRE(c.size() == a.size());  // monodisperse: the count depends on the container only
  std::size_t moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) moved += tms::norm(a.position[i] - c.position[i]) > 0.1 * spec.radius;
  CHECK(moved > a.size() * 9 / 10);
  CHECK(tms_test_green::all_inside(c, spec.container));
}

TEST_CASE_TEMPLATE("packing: the CUDA path and the host path give the same green body", B, TMS_TEST_BACKENDS) {
  if constexpr (std::is_same_v<B, tms::OpenMP>) {
    return;  // nothing to compare with
  } else {
    const auto& here = tms_test_green::cylinder_4000<B>();
    const auto& host = tms_test_green::cylinder_4000<tms::OpenMP>();
    REQUIRE(here.particles.size() == host.particles.size());
    // The start is the same numbers on every backend; the relaxation is a chaotic map, so a GPU's fused
    // multiply-adds may end in another packing: compare what it measures.
    const auto zh = tms::coordination(here.particles), zo = tms::coordination(host.particles);
    CHECK(zh.mean == tms_test::rel(zo.mean).epsilon(0.03));
    CHECK(here.report.packing_fraction == tms_test::rel(host.report.packing_fraction).epsilon(1e-12));
    CHECK(here.report.max_overlap < 1e-4);
  }
}

TEST_CASE_TEMPLATE("packing: box and sphere containers, log-normal sizes", B, TMS_TEST_BACKENDS) {
  SUBCASE("sphere, monodisperse") {
    tms::PackingSpec spec;
    spec.radius = 1e-7;
    spec.container = tms::Container::sphere({1e-6, -2e-6, 3e-6}, 1.45e-6);
    tms::PackingReport rep;
    const tms::ParticleSet p = tms::generate_packing(B{}, spec, &rep);
    CHECK(p.size() > 1500);
    CHECK(tms_test_green::all_inside(p, spec.container));
    CHECK(std::abs(rep.packing_fraction - 0.62) < 0.01);
    CHECK(tms::coordination(p).max_overlap_ratio < 0.0150);
  }
  SUBCASE("box, log-normal radii (sigma of ln R = 0.25)") {
    tms::PackingSpec spec;
    spec.radius = 1e-7;
    spec.log_sigma = 0.25;
    spec.container = tms::Container::box({-1e-6, -1e-6, 0}, {1.5e-6, 1.5e-6, 2.5e-6});
    tms::PackingReport rep;
    const tms::ParticleSet p = tms::generate_packing(B{}, spec, &rep);
    REQUIRE(p.size() > 1500);
    CHECK(tms_test_green::all_inside(p, spec.container));
    CHECK(std::abs(rep.packing_fraction - 0.62) < 0.01);
    CHECK(rep.max_overlap < 1e-4);
    // the radii (before scaling) follow the truncated log-normal: median R0, spread sigma
    std::vector<double> ln;
    for (double r : p.radius) ln.push_back(std::log(r / 1.015 / spec.radius));
    std::sort(ln.begin(), ln.end());
    double mean = 0, var = 0;
    for (double v : ln) mean += v / ln.size();
    for (double v : ln) var += (v - mean) * (v - mean) / (ln.size() - 1);
    CHECK(std::abs(ln[ln.size() / 2]) < 0.04);          // median ln(R/R0) = 0 (statistical: ~0.01)
    CHECK(std::sqrt(var) == tms_test::rel(0.25).epsilon(0.08));
    CHECK(ln.front() >= std::log(0.5) - 1e-12);
    CHECK(ln.back() <= std::log(2.0) + 1e-12);
  }
}

TEST_CASE_TEMPLATE("packing: two powders take their shares of the solid volume, mixed, each with its material", B,
                   TMS_TEST_BACKENDS) {
  tms::PackingSpec spec;
  spec.radius = 1e-7;
  spec.second_radius = 2e-7;
  spec.second_volume_fraction = 0.3;
  spec.packing_fraction = 0.55;
  spec.container = tms::Container::cylinder(2e-6, 4e-6);
  tms::PackingReport report;
  const tms::ParticleSet p = tms::generate_packing(B{}, spec, &report);
  double v[2] = {0, 0};
  std::size_t count[2] = {0, 0};
  bool sizes_ok = true, inside = true;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int m = p.material[i];
    REQUIRE((m == 0 || m == 1));
    sizes_ok = sizes_ok && p.radius[i] == (m == 0 ? spec.radius : spec.second_radius) * spec.radius_scale;
    inside = inside && spec.container.contains(p.position[i], p.radius[i], 1e-12);
    v[m] += tms::sphere_volume(p.radius[i]);
    ++count[m];
  }
  CHECK(sizes_ok);
  CHECK(inside);
  // The second powder's share of the solid volume, to one particle of its count.
  const double share = v[1] / (v[0] + v[1]), one = tms::sphere_volume(spec.second_radius * spec.radius_scale) / (v[0] + v[1]);
  CHECK(std::abs(share - 0.3) <= one);
  CHECK(report.packing_fraction == tms_test::rel(0.55).epsilon(0.01));
  // Mixed: each half of the cylinder (by height) holds a share of the coarse powder near the whole's.
  double v_low[2] = {0, 0};
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.position[i].z < 2e-6) v_low[p.material[i]] += tms::sphere_volume(p.radius[i]);
  CHECK(v_low[1] / (v_low[0] + v_low[1]) == tms_test::rel(0.3).epsilon(0.25));
  MESSAGE(count[0] << " fine and " << count[1] << " coarse particles, coarse share " << share);
}

TEST_CASE("packing: a bad spec is rejected with the parameter's name") {
  tms::PackingSpec spec;
  CHECK_THROWS_AS(tms::generate_packing(tms::OpenMP{}, spec), std::invalid_argument);  // no container
  spec.container = tms::Container::cylinder(1e-6, 2e-6);
  spec.packing_fraction = 0.70;  // 0.67 before scaling: above random close packing
  CHECK_THROWS_WITH_AS(tms::generate_packing(tms::OpenMP{}, spec), doctest::Contains("packing_fraction"),
                       std::invalid_argument);
  spec.packing_fraction = 0.62;
  spec.radius = 2e-6;  // does not fit
  CHECK_THROWS_WITH_AS(tms::generate_packing(tms::OpenMP{}, spec), doctest::Contains("radius"),
                       std::invalid_argument);
  spec.radius = 1e-7;
  spec.max_iterations = 3;  // cannot converge
  CHECK_THROWS_WITH_AS(tms::generate_packing(tms::OpenMP{}, spec), doctest::Contains("max_iterations"),
                       std::runtime_error);
}

TEST_CASE("coordination and fabric: lattices with known answers") {
  // simple cubic, spacing a, radius 0.51 a: 6 contacts inside, normals along the axes (F = I/3);
  // fcc-like second neighbours at sqrt(2) a > 1.02 a are not in contact
  const double a = 1.0;
  const int m = 6;
  tms::ParticleSet p;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) p.add({i * a, j * a, k * a}, 0.51 * a);
  const auto z = tms::coordination(p);
  CHECK(z.contacts == static_cast<std::size_t>(3 * m * m * (m - 1)));
  CHECK(z.contacts_per_particle[(2 * m + 2) * m + 2] == 6);  // an interior site
  CHECK(z.contacts_per_particle[0] == 3);                    // a corner
  CHECK(z.max_overlap_ratio == tms_test::rel(0.02 / 1.02));
  CHECK(z.rattlers == 0);
  const auto f = tms::fabric_tensor(p);
  for (double l : f.eigenvalues) CHECK(l == tms_test::rel(1.0 / 3.0).epsilon(1e-12));

  // a chain of 5 touching spheres plus a free one: with min_contacts = 2 the ends are rattlers, then
  // their neighbours, ... the whole chain goes; the free sphere is a rattler too
  tms::ParticleSet chain;
  for (int i = 0; i < 5; ++i) chain.add({1.9 * i, 0, 0}, 1.0);
  chain.add({100, 0, 0}, 1.0);
  const auto zc = tms::coordination(chain);
  CHECK(zc.contacts == 4);
  CHECK(zc.mean == tms_test::rel(8.0 / 6.0));
  CHECK(zc.rattlers == 6);
  CHECK(zc.mean_without_rattlers == 0.0);
  // a ring of 4 (each with 2 contacts) survives min_contacts = 2 but not 3
  tms::ParticleSet ring;
  ring.add({0, 0, 0}, 1.0);
  ring.add({1.9, 0, 0}, 1.0);
  ring.add({1.9, 1.9, 0}, 1.0);
  ring.add({0, 1.9, 0}, 1.0);
  CHECK(tms::coordination(ring).rattlers == 0);
  CHECK(tms::coordination(ring).mean_without_rattlers == tms_test::rel(2.0));
  CHECK(tms::coordination(ring, 3).rattlers == 4);
  // a uniaxial fabric: all normals along z -> eigenvalues 0, 0, 1
  const auto fz = tms::fabric_tensor(std::vector<tms::Vec3>{{0, 0, 1}, {0, 0, -2}});
  CHECK(fz.eigenvalues[2] == tms_test::rel(1.0));
  CHECK(std::abs(fz.eigenvalues[0]) < 1e-5);
  CHECK(fz.anisotropy() == tms_test::rel(2.0));
}
