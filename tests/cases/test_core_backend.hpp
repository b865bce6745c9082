// The backend contract (tms/concepts.hpp) on every backend: each algorithm the core uses, with the
// same meaning everywhere: exact maxima and minima that are NaN when any value is (of either sign),
// sums that propagate NaN and give the same bits twice, empty ranges, scans, stable sorts, round trips.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <vector>

#include <tms/backend/openmp.hpp>
#include <tms/tms.hpp>

#include "cases/test_core_mechanics.hpp"  // tms_test::Rng
#include "support/approx.hpp"

namespace tms_test_backend {

// f(i) = v[i] (a device functor: the tests' bodies hold no device lambdas).
struct ValueAt {
  const double* v;
  TMS_HD double operator()(std::size_t i) const { return v[i]; }
};

// Something that names its storage but provides none of the algorithms.
struct StorageOnly {
  static constexpr const char* name = "storage-only";
  template <class T>
  using vector = std::vector<T>;
};

}  // namespace tms_test_backend

TEST_CASE("Backend: the concept names every algorithm, and refuses what lacks them") {
  static_assert(tms::Backend<tms::OpenMP>);
  static_assert(!tms::Backend<tms_test_backend::StorageOnly>);
  static_assert(!tms::Backend<int>);
}

TEST_CASE_TEMPLATE("Backend: reductions, NaN included, scans, sorts and transfers mean the same on every backend", B,
                   TMS_TEST_BACKENDS) {
  using namespace tms_test_backend;
  static_assert(tms::Backend<B>);
  const B b{};
  const std::size_t n = 10007;  // several reduction chunks and threads' parts
  tms_test::Rng rng{42};
  std::vector<double> host(n);
  for (double& x : host) x = rng.uniform(-1e3, 1e3);
  typename B::template vector<double> dev;
  tms::from_host(b, host, dev);
  CHECK(tms::to_host(b, dev) == host);
  const ValueAt f{tms::raw(dev)};

  CHECK(tms::reduce_max(b, n, f) == *std::max_element(host.begin(), host.end()));
  CHECK(tms::reduce_min(b, n, f) == *std::min_element(host.begin(), host.end()));
  const double sum = tms::reduce_sum(b, n, f);
  CHECK(tms::reduce_sum(b, n, f) == sum);  // the same bits on every call
  CHECK(sum == tms_test::rel(std::accumulate(host.begin(), host.end(), 0.0)).epsilon(1e-12));

  // A NaN anywhere, with either sign bit, is the result of max, min and sum.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::size_t where : {std::size_t{0}, n / 2, n - 1})
    for (const double bad : {nan, -nan}) {
      std::vector<double> with = host;
      with[where] = bad;
      tms::from_host(b, with, dev);
      const ValueAt g{tms::raw(dev)};
      CHECK(std::isnan(tms::reduce_max(b, n, g)));
      CHECK(std::isnan(tms::reduce_min(b, n, g)));
      CHECK(std::isnan(tms::reduce_sum(b, n, g)));
    }
  // Infinities: exact extremes; +inf and -inf sum to NaN.
  {
    std::vector<double> with = host;
    with[3] = HUGE_VAL;
    with[n - 3] = -HUGE_VAL;
    tms::from_host(b, with, dev);
    const ValueAt g{tms::raw(dev)};
    CHECK(tms::reduce_max(b, n, g) == HUGE_VAL);
    CHECK(tms::reduce_min(b, n, g) == -HUGE_VAL);
    CHECK(std::isnan(tms::reduce_sum(b, n, g)));
  }
  // Empty ranges.
  CHECK(tms::reduce_max(b, 0, f) == -HUGE_VAL);
  CHECK(tms::reduce_min(b, 0, f) == HUGE_VAL);
  CHECK(tms::reduce_sum(b, 0, f) == 0.0);

  // Exclusive scan, in place too.
  std::vector<int> counts(n);
  for (std::size_t i = 0; i < n; ++i) counts[i] = static_cast<int>(i % 7);
  typename B::template vector<int> in, out;
  tms::from_host(b, counts, in);
  const int total = tms::exclusive_scan(b, in, out);
  const std::vector<int> scanned = tms::to_host(b, out);
  int s = 0;
  bool scan_ok = true;
  for (std::size_t i = 0; i < n; ++i) {
    scan_ok = scan_ok && scanned[i] == s;
    s += counts[i];
  }
  CHECK(scan_ok);
  CHECK(total == s);
  CHECK(tms::exclusive_scan(b, in, in) == s);
  CHECK(tms::to_host(b, in) == scanned);

  // Stable sort by key: equal keys keep their order.
  std::vector<long long> keys(n);
  std::vector<int> values(n);
  for (std::size_t i = 0; i < n; ++i) keys[i] = static_cast<long long>((i * 7919) % 101), values[i] = static_cast<int>(i);
  typename B::template vector<long long> dk;
  typename B::template vector<int> dv;
  tms::from_host(b, keys, dk);
  tms::from_host(b, values, dv);
  tms::stable_sort_by_key(b, dk, dv);
  tms::fence(b);
  const std::vector<long long> sk = tms::to_host(b, dk);
  const std::vector<int> sv = tms::to_host(b, dv);
  bool sorted = true;
  for (std::size_t i = 1; i < n; ++i)
    sorted = sorted && (sk[i - 1] < sk[i] || (sk[i - 1] == sk[i] && sv[i - 1] < sv[i])) && keys[static_cast<std::size_t>(sv[i])] == sk[i];
  CHECK(sorted);
}
