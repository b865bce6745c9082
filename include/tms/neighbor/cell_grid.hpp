// tms/neighbor/cell_grid.hpp: a uniform cell grid over the particles' bounding box, built on the
// backend (sort of particle indices by cell, then per-cell ranges by binary search). Used by the
// Verlet list builder; a cell is at least as wide as the largest interaction distance, so every
// partner of a particle lies in its own or one of the 26 adjacent cells.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "tms/concepts.hpp"
#include "tms/core/vec3.hpp"

namespace tms {

struct CellGridView {
  Vec3 origin;
  double inverse_cell_size;
  int nx, ny, nz;
  const int* cell_start;    // ncells + 1 offsets into sorted_index
  const int* sorted_index;  // particle indices ordered by cell (stable: ascending index within a cell)

  TMS_HD TMS_INLINE int clamp_axis(double u, int n) const {
    const int c = static_cast<int>(std::floor(u * inverse_cell_size));
    return c < 0 ? 0 : (c >= n ? n - 1 : c);
  }
  TMS_HD TMS_INLINE void cell_of(const Vec3& x, int& cx, int& cy, int& cz) const {
    cx = clamp_axis(x.x - origin.x, nx);
    cy = clamp_axis(x.y - origin.y, ny);
    cz = clamp_axis(x.z - origin.z, nz);
  }
  TMS_HD TMS_INLINE long long linear(int cx, int cy, int cz) const {
    return (static_cast<long long>(cz) * ny + cy) * nx + cx;
  }
  // Calls f(j) for every particle j in the 27 cells around x.
  template <class F>
  TMS_HD TMS_INLINE void for_each_near(const Vec3& x, F&& f) const {
    int cx, cy, cz;
    cell_of(x, cx, cy, cz);
    for (int z = cz - 1; z <= cz + 1; ++z) {
      if (z < 0 || z >= nz) continue;
      for (int y = cy - 1; y <= cy + 1; ++y) {
        if (y < 0 || y >= ny) continue;
        const int x0 = cx > 0 ? cx - 1 : 0, x1 = cx + 1 < nx ? cx + 1 : nx - 1;
        // cells x0..x1 of a row are contiguous in the linear order
        const long long c0 = linear(x0, y, z), c1 = linear(x1, y, z);
        for (int k = cell_start[c0]; k < cell_start[c1 + 1]; ++k) f(sorted_index[k]);
      }
    }
  }
};

template <Backend B>
class CellGrid {
 public:
  template <class T>
  using vec = typename B::template vector<T>;

  // Bins n positions into cells of at least `min_cell_size`; the cell count is capped near 4 n
  // (cells grow when the particles are spread thin, as in a dilute cloud).
  void build(const B& backend, const Vec3* position, std::size_t n, double min_cell_size) {
    if (!(min_cell_size > 0.0) || !std::isfinite(min_cell_size))
      throw std::invalid_argument("tms::CellGrid: cell size must be finite and > 0, got " +
                                  std::to_string(min_cell_size));
    const Vec3* x = position;
    Vec3 lo{reduce_min(backend, n, TMS_LAMBDA(std::size_t i) { return x[i].x; }),
            reduce_min(backend, n, TMS_LAMBDA(std::size_t i) { return x[i].y; }),
            reduce_min(backend, n, TMS_LAMBDA(std::size_t i) { return x[i].z; })};
    Vec3 hi{reduce_max(backend, n, TMS_LAMBDA(std::size_t i) { return x[i].x; }),
            reduce_max(backend, n, TMS_LAMBDA(std::size_t i) { return x[i].y; }),
            reduce_max(backend, n, TMS_LAMBDA(std::size_t i) { return x[i].z; })};
    if (n == 0) lo = hi = Vec3{};
    if (!std::isfinite(lo.x + lo.y + lo.z + hi.x + hi.y + hi.z))
      throw std::runtime_error("tms::CellGrid: a particle position is NaN or infinite");
    const Vec3 extent = hi - lo;
    double h = min_cell_size;
    const double cap = 4.0 * static_cast<double>(n) + 64.0;
    auto cells = [&](double s) {
      return (std::floor(extent.x / s) + 1) * (std::floor(extent.y / s) + 1) * (std::floor(extent.z / s) + 1);
    };
    while (cells(h) > cap) h *= 1.25;
    nx_ = static_cast<int>(std::floor(extent.x / h)) + 1;
    ny_ = static_cast<int>(std::floor(extent.y / h)) + 1;
    nz_ = static_cast<int>(std::floor(extent.z / h)) + 1;
    origin_ = lo;
    inverse_cell_size_ = 1.0 / h;
    const long long ncells = static_cast<long long>(nx_) * ny_ * nz_;

    keys_.resize(n);
    sorted_index_.resize(n);
    cell_start_.resize(static_cast<std::size_t>(ncells) + 1);
    long long* key = raw(keys_);
    int* idx = raw(sorted_index_);
    const CellGridView g = view_unsorted();
    parallel_for(backend, n, TMS_LAMBDA(std::size_t i) {
      int cx, cy, cz;
      g.cell_of(x[i], cx, cy, cz);
      key[i] = g.linear(cx, cy, cz);
      idx[i] = static_cast<int>(i);
    });
    stable_sort_by_key(backend, keys_, sorted_index_);
    key = raw(keys_);
    int* start = raw(cell_start_);
    const long long nk = static_cast<long long>(n);
    parallel_for(backend, static_cast<std::size_t>(ncells) + 1, TMS_LAMBDA(std::size_t c) {
      // first sorted position whose key >= c
      long long a = 0, b = nk;
      const long long cc = static_cast<long long>(c);
      while (a < b) {
        const long long m = (a + b) / 2;
        if (key[m] < cc) a = m + 1; else b = m;
      }
      start[c] = static_cast<int>(a);
    });
  }

  CellGridView view() const {
    return {origin_, inverse_cell_size_, nx_, ny_, nz_, raw(cell_start_), raw(sorted_index_)};
  }
  double cell_size() const { return 1.0 / inverse_cell_size_; }
  long long cell_count() const { return static_cast<long long>(nx_) * ny_ * nz_; }
  std::size_t memory_bytes() const { return allocated_bytes(keys_, sorted_index_, cell_start_); }

 private:
  CellGridView view_unsorted() const { return {origin_, inverse_cell_size_, nx_, ny_, nz_, nullptr, nullptr}; }
  Vec3 origin_{};
  double inverse_cell_size_ = 1.0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  vec<long long> keys_;
  vec<int> sorted_index_;
  vec<int> cell_start_;
};

}  // namespace tms
