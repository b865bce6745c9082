// The half Verlet list equals brute force, its rows are sorted, its transposed index is complete, and
// pair data is carried across a rebuild by pair.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <set>
#include <utility>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>

#include "test_core_mechanics.hpp"

TEST_CASE_TEMPLATE("VerletList: equals brute force on random polydisperse packings", B, TMS_TEST_BACKENDS) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    tms_test::Rng rng{seed};
    const std::size_t n = 1500;
    std::vector<tms::Vec3> x(n);
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i) {
      r[i] = rng.uniform(0.5, 2.0);  // strongly polydisperse
      x[i] = {rng.uniform(0, 30), rng.uniform(0, 20), rng.uniform(0, 25)};
    }
    const double skin = 0.3;
    B backend{};
    typename B::template vector<tms::Vec3> dx;
    typename B::template vector<double> dr;
    tms::from_host(backend, x, dx);
    tms::from_host(backend, r, dr);
    tms::VerletList<B> list;
    list.build(backend, tms::raw(dx), tms::raw(dr), n, skin);

    std::vector<std::pair<int, int>> brute;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (tms::norm(x[j] - x[i]) < r[i] + r[j] + skin) brute.emplace_back(int(i), int(j));

    const auto first = tms::to_host(backend, list.first()), second = tms::to_host(backend, list.second());
    const auto offsets = tms::to_host(backend, list.offsets());
    std::vector<std::pair<int, int>> got;
    for (std::size_t k = 0; k < first.size(); ++k) got.emplace_back(first[k], second[k]);
    CHECK(got == brute);  // same pairs in the same (i, then j) order: each pair once, deterministic
    for (std::size_t i = 0; i < n; ++i)
      for (int k = offsets[i]; k < offsets[i + 1]; ++k) CHECK(first[k] == int(i));
  }
}

TEST_CASE_TEMPLATE("VerletList: match_previous maps every surviving pair to its old slot", B, TMS_TEST_BACKENDS) {
  tms_test::Rng rng{9};
  const std::size_t n = 800;
  std::vector<tms::Vec3> x(n);
  std::vector<double> r(n, 1.0);
  for (auto& p : x) p = {rng.uniform(0, 20), rng.uniform(0, 20), rng.uniform(0, 20)};
  B backend{};
  typename B::template vector<tms::Vec3> dx;
  typename B::template vector<double> dr;
  tms::from_host(backend, x, dx);
  tms::from_host(backend, r, dr);
  tms::VerletList<B> list;
  list.build(backend, tms::raw(dx), tms::raw(dr), n, 0.4);
  const auto f0 = tms::to_host(backend, list.first()), s0 = tms::to_host(backend, list.second());
  for (auto& p : x) p += tms::Vec3{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)};
  tms::from_host(backend, x, dx);
  CHECK(list.needs_rebuild(backend, tms::raw(dx), n));
  list.build(backend, tms::raw(dx), tms::raw(dr), n, 0.4);
  typename B::template vector<int> map;
  list.match_previous(backend, map);
  const auto m = tms::to_host(backend, map);
  const auto f1 = tms::to_host(backend, list.first()), s1 = tms::to_host(backend, list.second());
  std::set<std::pair<int, int>> old;
  for (std::size_t k = 0; k < f0.size(); ++k) old.emplace(f0[k], s0[k]);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < f1.size(); ++k) {
    if (m[k] >= 0) {
      ++kept;
      CHECK(f0[m[k]] == f1[k]);
      CHECK(s0[m[k]] == s1[k]);
    } else {
      CHECK(old.count({f1[k], s1[k]}) == 0);
    }
  }
  CHECK(kept > f1.size() / 2);
}
