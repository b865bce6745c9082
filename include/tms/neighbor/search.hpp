// tms/neighbor/search.hpp: the neighbour-search policy of a Simulation and what it must provide.
#pragma once

#include <concepts>
#include <cstddef>

#include "tms/concepts.hpp"
#include "tms/core/vec3.hpp"
#include "tms/neighbor/verlet_list.hpp"

namespace tms {

// The half Verlet list over a cell grid (tms/neighbor/verlet_list.hpp).
struct VerletSearch {
  template <class B>
  using list = VerletList<B>;
};

// A search names a list type per backend that builds a half list of the pairs within
// R_i + R_j + reach + skin (reach: the largest interaction range of the laws, 0 for touching-only
// physics), says when it must be rebuilt, maps the new pairs to the last build's, and hands kernels a
// PairListView.
template <class S, class B>
concept NeighborSearch = Backend<B> && requires { typename S::template list<B>; } &&
    requires(typename S::template list<B>& l, const B& b, const Vec3* x, const double* r, std::size_t n,
             typename B::template vector<int>& map) {
      l.build(b, x, r, n, 1.0, 0.0);
      { l.needs_rebuild(b, x, n) } -> std::convertible_to<bool>;
      l.match_previous(b, map);
      { l.view() } -> std::convertible_to<PairListView>;
      { l.pair_count() } -> std::convertible_to<std::size_t>;
    };

}  // namespace tms
