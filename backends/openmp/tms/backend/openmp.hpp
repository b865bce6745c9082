// tms/backend/openmp.hpp: the host backend. Storage is std::vector, kernels are OpenMP loops.
// Every algorithm tms needs from a backend is here; the CUDA backend (tms/backend/cuda.hpp) provides
// the same functions over Thrust. Nothing else in tms is backend-specific.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <numeric>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "tms/concepts.hpp"
#include "tms/config.hpp"

namespace tms {

struct OpenMP {
  static constexpr const char* name = "openmp";
  template <class T>
  using vector = std::vector<T>;
  int threads = 0;  // OpenMP threads for tms kernels; 0 = the OpenMP default (OMP_NUM_THREADS)

  int thread_count() const {
#if defined(_OPENMP)
    return threads > 0 ? threads : omp_get_max_threads();
#else
    return 1;
#endif
  }
};

// raw() for std::vector is in tms/core/execution.hpp (raw_access).

template <class T>
std::vector<T> to_host(const OpenMP&, const std::vector<T>& v) { return v; }
template <class T>
void from_host(const OpenMP&, const std::vector<T>& h, std::vector<T>& v) { v = h; }

namespace detail {
// Fixed-size chunks make host reductions independent of the thread count (bit-identical sums).
inline constexpr std::size_t reduce_chunk = 2048;
// Loops shorter than this run on the calling thread: a parallel region costs more than they do.
inline constexpr std::ptrdiff_t parallel_threshold = 2048;
}  // namespace detail

// f(i) for i in [0, n), statically scheduled (each thread gets one contiguous block).
template <class F>
void parallel_for(const OpenMP& b, std::size_t n, F f) {
  const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) num_threads(b.thread_count()) if (m > detail::parallel_threshold)
  for (std::ptrdiff_t i = 0; i < m; ++i) f(static_cast<std::size_t>(i));
}

namespace detail {
// New bounds for `bal` over [0, n): the measured cost of each part spread evenly over its indices, the
// bounds put at equal shares of the total, and each bound moved half way there (a disturbed call moves
// the split by at most half; every part keeps at least 1/8 of an even share).
inline void rebalance(LoopBalance& bal, std::size_t n) {
  const std::size_t parts = bal.seconds.size();
  double total = 0;
  for (double s : bal.seconds) total += s;
  if (!(total > 0)) return;
  std::vector<std::size_t> next(bal.bounds);
  std::size_t t = 0;
  double before = 0;  // cost of the parts before t
  for (std::size_t j = 1; j < parts; ++j) {
    const double share = total * static_cast<double>(j) / static_cast<double>(parts);
    while (t + 1 < parts && before + bal.seconds[t] < share) before += bal.seconds[t++];
    const double lo = static_cast<double>(bal.bounds[t]), width = static_cast<double>(bal.bounds[t + 1]) - lo;
    const double x = bal.seconds[t] > 0 ? lo + width * (share - before) / bal.seconds[t] : lo;
    next[j] = static_cast<std::size_t>(0.5 * (static_cast<double>(bal.bounds[j]) + x));
  }
  const std::size_t min_width = n / (8 * parts);
  for (std::size_t j = 1; j < parts; ++j) next[j] = std::max(next[j], next[j - 1] + min_width);
  for (std::size_t j = parts - 1; j >= 1; --j) next[j] = std::min(next[j], next[j + 1] - std::min(min_width, next[j + 1]));
  bal.bounds.swap(next);
}
}  // namespace detail

// f(i) for i in [begin, end), with f inlined into the loop (GCC otherwise calls a large kernel body once
// per index, reloading its captures every time).
template <class F>
#if defined(__GNUC__)
__attribute__((flatten))
#endif
void run_range(const F& f, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) f(i);
}

// parallel_for with each thread's contiguous part moved toward equal measured time (tms/concepts.hpp).
template <class F, unsigned T, unsigned M, unsigned L>
void parallel_for_balanced(const OpenMP& b, LoopBalance& bal, std::size_t n, F f, LaunchShape<T, M, L>,
                           std::size_t items_per_index = 1) {
  const int threads = b.thread_count();
  if (threads <= 1 || static_cast<std::ptrdiff_t>(n * items_per_index) <= detail::parallel_threshold) {
    run_range(f, 0, n);
    return;
  }
  const std::size_t parts = static_cast<std::size_t>(threads);
  if (bal.bounds.size() != parts + 1) {  // first call, or another thread count: even parts
    bal.bounds.assign(parts + 1, 0);
    for (std::size_t t = 0; t <= parts; ++t) bal.bounds[t] = n * t / parts;
    bal.seconds.assign(parts, 0.0);
  } else if (bal.bounds.back() != n) {  // the range changed (a rebuild): the same fractions of it
    const std::size_t old = bal.bounds.back();
    for (std::size_t t = 0; t <= parts; ++t)
      bal.bounds[t] = static_cast<std::size_t>(static_cast<double>(bal.bounds[t]) / static_cast<double>(old) * static_cast<double>(n));
    bal.bounds.back() = n;
  }
#if defined(_OPENMP)
#pragma omp parallel num_threads(threads)
  {
    const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
    for (std::size_t t = static_cast<std::size_t>(omp_get_thread_num()); t < parts; t += team) {
      const double start = omp_get_wtime();
      run_range(f, bal.bounds[t], bal.bounds[t + 1]);
      bal.seconds[t] = omp_get_wtime() - start;
    }
  }
  detail::rebalance(bal, n);
#else
  for (std::size_t i = 0; i < n; ++i) f(i);
#endif
}

// The staged loop (tms/core/execution.hpp) in blocks of 32 indices: the block's first stage (one call of
// prepare), then settle for each index (those that need their second stage gathered without a branch),
// then those second stages. A host core overlaps the block's independent first stages (the pair pass's
// square roots and divisions), and the second stages run without the branch that a third of the pair
// pass's indices (open pairs, at random) would mispredict; `whole` is not used.
template <class Stage, class Whole, class Prepare, class Settle, class Finish, unsigned T, unsigned M, unsigned L>
void parallel_for_staged(const OpenMP& b, LoopBalance& bal, std::size_t n, Whole, Prepare prepare, Settle settle,
                         Finish finish, LaunchShape<T, M, L> shape) {
  constexpr std::size_t block = 32;
  static_assert(std::is_trivially_copyable_v<Stage> && std::is_trivially_destructible_v<Stage>,
                "parallel_for_staged: the stage must be trivially copyable (its slots are left unset until prepare)");
  parallel_for_balanced(b, bal, (n + block - 1) / block, [=](std::size_t blk) {
    const std::size_t k0 = blk * block, m = n - k0 < block ? n - k0 : block;
    alignas(Stage) unsigned char slots[sizeof(Stage) * block];  // not zeroed: prepare writes every slot used
    Stage* stage = std::launder(reinterpret_cast<Stage*>(slots));
    unsigned char needed[block];
    prepare(k0, m, stage);
    std::size_t count = 0;
    for (std::size_t q = 0; q < m; ++q) {
      needed[count] = static_cast<unsigned char>(q);
      count += settle(k0 + q, stage[q]) ? 1 : 0;
    }
    for (std::size_t t = 0; t < count; ++t) finish(k0 + needed[t], stage[needed[t]]);
  }, shape, block);
}

// Sum of f(i): chunk sums in parallel, then the chunk sums in order: deterministic for any thread count.
template <class F>
double reduce_sum(const OpenMP& b, std::size_t n, F f) {
  const std::size_t chunks = (n + detail::reduce_chunk - 1) / detail::reduce_chunk;
  std::vector<double> partial(chunks, 0.0);
  parallel_for(b, chunks, [&](std::size_t c) {
    double s = 0.0;
    const std::size_t e = std::min(n, (c + 1) * detail::reduce_chunk);
    for (std::size_t i = c * detail::reduce_chunk; i < e; ++i) s += f(i);
    partial[c] = s;
  });
  double s = 0.0;
  for (double p : partial) s += p;
  return s;
}

// The largest f(i), exact; NaN if any f(i) is NaN (std::max alone would drop it).
template <class F>
double reduce_max(const OpenMP& b, std::size_t n, F f) {
  double m = -std::numeric_limits<double>::infinity();
  int nan = 0;
  const std::ptrdiff_t k = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) reduction(max : m) reduction(| : nan) num_threads(b.thread_count()) if (k > detail::parallel_threshold)
  for (std::ptrdiff_t i = 0; i < k; ++i) {
    const double v = static_cast<double>(f(static_cast<std::size_t>(i)));
    if (v != v) nan = 1;
    else m = std::max(m, v);
  }
  return nan ? std::numeric_limits<double>::quiet_NaN() : m;
}

template <class F>
double reduce_min(const OpenMP& b, std::size_t n, F f) {
  return -reduce_max(b, n, [&](std::size_t i) { return -static_cast<double>(f(i)); });
}

// out[i] = sum_{k<i} in[k]; returns the total. out may alias in.
template <class T>
T exclusive_scan(const OpenMP&, const std::vector<T>& in, std::vector<T>& out) {
  const std::size_t n = in.size();
  out.resize(n);
  T s{};
  for (std::size_t i = 0; i < n; ++i) {
    const T v = in[i];
    out[i] = s;
    s += v;
  }
  return s;
}

// Sorts values by keys, keeping the order of equal keys (deterministic).
template <class K, class V>
void stable_sort_by_key(const OpenMP&, std::vector<K>& keys, std::vector<V>& values) {
  const std::size_t n = keys.size();
  std::vector<std::uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0u);
  std::stable_sort(perm.begin(), perm.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  std::vector<K> k2(n);
  std::vector<V> v2(n);
  for (std::size_t i = 0; i < n; ++i) {
    k2[i] = keys[perm[i]];
    v2[i] = values[perm[i]];
  }
  keys.swap(k2);
  values.swap(v2);
}

// Makes sure every kernel launched so far has finished (a no-op on the host).
inline void fence(const OpenMP&) {}

}  // namespace tms
