// tms/neighbor/verlet_list.hpp: half Verlet list with a skin, built on the backend from a cell grid.
//
// Each pair (i < j) appears once, in row i (CSR), and each row is sorted by j: the list's order is a
// function of the particle positions alone, so it is the same on every backend and every run. The
// transposed index (for each particle, the pairs where it is j, in ascending pair order) lets a
// per-particle gather sum pair results without atomics, in a fixed order.
//
// Rebuilt only when the largest displacement since the last build exceeds half the skin. Per-pair
// data (contact state) is carried across a rebuild with `match_previous`, keyed by the pair (i, j).
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "tms/concepts.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/neighbor/cell_grid.hpp"

namespace tms {

// What kernels see of the pair list.
struct PairListView {
  const int* offsets;          // n + 1: row i holds pairs offsets[i] .. offsets[i+1]-1
  const int* first;            // i of each pair
  const int* second;           // j of each pair
  const int* reverse_offsets;  // n + 1: particle p is `second` of pairs reverse_pairs[ro[p] .. ro[p+1]-1]
  const int* reverse_pairs;
  std::size_t pair_count;
};

namespace detail {
// The partners j > i of particle i within R_i + R_j + reach + skin, found through the cell grid.
struct HalfPartners {
  CellGridView grid;
  const Vec3* position;
  const double* radius;
  double reach, skin;

  template <class F>
  TMS_HD TMS_INLINE void operator()(int i, F&& f) const {
    const Vec3 xi = position[i];
    const double ri = radius[i];
    grid.for_each_near(xi, [&](int j) {
      if (j <= i) return;
      const double cut = ri + radius[j] + reach + skin;
      if (norm2(position[j] - xi) < cut * cut) f(j);
    });
  }
};
}  // namespace detail

template <Backend B>
class VerletList {
 public:
  template <class T>
  using vec = typename B::template vector<T>;

  struct Params {
    double skin = 0;  // [m]; pairs closer than R_i + R_j + skin are listed
  };

  // Builds the list for n particles: the pairs closer than R_i + R_j + reach + skin (reach: how far
  // across a gap the physics acts, 0 for touching pairs only). Keeps the previous rows so that
  // match_previous can map pairs. Rebuild when a particle has moved half the skin (needs_rebuild).
  void build(const B& backend, const Vec3* position, const double* radius, std::size_t n, double skin, double reach = 0.0) {
    if (!(skin >= 0.0) || !std::isfinite(skin))
      throw std::invalid_argument("tms::VerletList: skin must be finite and >= 0, got " + std::to_string(skin));
    if (!(reach >= 0.0) || !std::isfinite(reach))
      throw std::invalid_argument("tms::VerletList: reach must be finite and >= 0, got " + std::to_string(reach));
    const double rmax = n ? reduce_max(backend, n, TMS_LAMBDA(std::size_t i) { return radius[i]; }) : 0.0;
    grid_.build(backend, position, n, 2.0 * rmax + reach + skin);

    previous_offsets_.swap(offsets_);
    previous_second_.swap(second_);
    offsets_.resize(n + 1);
    counts_.resize(n + 1);
    int* count = raw(counts_);
    const detail::HalfPartners partners{grid_.view(), position, radius, reach, skin};
    parallel_for(backend, n, TMS_LAMBDA(std::size_t ii) {
      int c = 0;
      partners(static_cast<int>(ii), [&](int) { ++c; });
      count[ii] = c;
    });
    parallel_for(backend, 1, TMS_LAMBDA(std::size_t) { count[n] = 0; });
    const int total = exclusive_scan(backend, counts_, offsets_);
    pair_count_ = static_cast<std::size_t>(total);
    first_.resize(pair_count_);
    second_.resize(pair_count_);
    const int* off = raw(offsets_);
    int* fi = raw(first_);
    int* se = raw(second_);
    parallel_for(backend, n, TMS_LAMBDA(std::size_t ii) {
      const int i = static_cast<int>(ii);
      const int b = off[i];
      int c = 0;
      partners(i, [&](int j) {  // insertion into the sorted row
        int k = b + c;
        while (k > b && se[k - 1] > j) {
          se[k] = se[k - 1];
          --k;
        }
        se[k] = j;
        ++c;
      });
      for (int k = b; k < b + c; ++k) fi[k] = i;
    });

    // Transposed index: pairs sorted (stably) by their second particle.
    reverse_keys_ = second_;
    reverse_pairs_.resize(pair_count_);
    int* rp = raw(reverse_pairs_);
    parallel_for(backend, pair_count_, TMS_LAMBDA(std::size_t p) { rp[p] = static_cast<int>(p); });
    stable_sort_by_key(backend, reverse_keys_, reverse_pairs_);
    reverse_offsets_.resize(n + 1);
    const int* rk = raw(reverse_keys_);
    int* ro = raw(reverse_offsets_);
    const int np = total;
    parallel_for(backend, n + 1, TMS_LAMBDA(std::size_t pp) {
      const int p = static_cast<int>(pp);
      int a = 0, e = np;
      while (a < e) {
        const int m = (a + e) / 2;
        if (rk[m] < p) a = m + 1; else e = m;
      }
      ro[pp] = a;
    });

    reference_position_.resize(n);
    Vec3* ref = raw(reference_position_);
    parallel_for(backend, n, TMS_LAMBDA(std::size_t i) { ref[i] = position[i]; });
    skin_ = skin;
    reach_ = reach;
    ++builds_;
  }

  // For every pair of the current list, the index of the same pair (i, j) in the list before the last
  // build, or -1 if it is new. Writes pair_count() entries to `out`.
  void match_previous(const B& backend, vec<int>& out) const {
    out.resize(pair_count_);
    int* o = raw(out);
    const int* fi = raw(first_);
    const int* se = raw(second_);
    const int* po = raw(previous_offsets_);
    const int* ps = raw(previous_second_);
    const std::size_t nprev_rows = previous_offsets_.size();
    parallel_for(backend, pair_count_, TMS_LAMBDA(std::size_t p) {
      const int i = fi[p], j = se[p];
      int found = -1;
      if (static_cast<std::size_t>(i) + 1 < nprev_rows) {
        int a = po[i], e = po[i + 1];
        while (a < e) {
          const int m = (a + e) / 2;
          if (ps[m] < j) a = m + 1; else e = m;
        }
        if (a < po[i + 1] && ps[a] == j) found = a;
      }
      o[p] = found;
    });
  }

  // Largest displacement since the last build exceeds half the skin?
  bool needs_rebuild(const B& backend, const Vec3* position, std::size_t n) const {
    if (reference_position_.size() != n) return true;
    const Vec3* ref = raw(reference_position_);
    const double d2 = reduce_max(backend, n, TMS_LAMBDA(std::size_t i) { return norm2(position[i] - ref[i]); });
    const double half = 0.5 * skin_;
    return !(d2 <= half * half);  // NaN positions force a rebuild, which then reports them
  }

  PairListView view() const {
    return {raw(offsets_), raw(first_), raw(second_), raw(reverse_offsets_), raw(reverse_pairs_), pair_count_};
  }
  std::size_t pair_count() const { return pair_count_; }
  std::size_t build_count() const { return builds_; }
  double skin() const { return skin_; }
  double reach() const { return reach_; }
  const vec<int>& first() const { return first_; }
  const vec<int>& second() const { return second_; }
  const vec<int>& offsets() const { return offsets_; }
  // Device memory held by the list, its cell grid and the previous build's rows [B].
  std::size_t memory_bytes() const {
    return grid_.memory_bytes() + allocated_bytes(offsets_, counts_, first_, second_, reverse_keys_, reverse_offsets_,
                                                  reverse_pairs_, previous_offsets_, previous_second_, reference_position_);
  }

 private:
  CellGrid<B> grid_;
  vec<int> offsets_, counts_, first_, second_, reverse_keys_, reverse_offsets_, reverse_pairs_;
  vec<int> previous_offsets_, previous_second_;
  vec<Vec3> reference_position_;
  std::size_t pair_count_ = 0, builds_ = 0;
  double skin_ = 0, reach_ = 0;
};

}  // namespace tms
