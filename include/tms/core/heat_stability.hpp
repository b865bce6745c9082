// tms/core/heat_stability.hpp: the stability limit of the explicit heat update (eq. 11, docs/heat.md):
// dt < min_i C_i / sum_j G_ij, with C_i = m_i c_p(T_i) and G_ij the conductances of particle i's pairs
// and of its surface to the environment, over the current contacts.
#pragma once

#include <cmath>
#include <cstddef>

#include "tms/concepts.hpp"
#include "tms/neighbor/verlet_list.hpp"

namespace tms {

// The largest stable heat step [s] (infinite if nothing exchanges heat). `conductance` is a backend
// vector kept by the caller for the pairs' G_ij (no allocation per check). with_surface = false leaves
// the surface terms out (to tell which binds).
template <class Physics, class B, class View, class Vector>
double max_stable_heat_step(const B& backend, const View& p, const PairListView& l, const typename Physics::Constants& c,
                            Vector& conductance, bool with_surface = true) {
  using Heat = typename Physics::heat_type;
  if constexpr (!Physics::heat_checked) {
    return HUGE_VAL;
  } else {
    conductance.resize(Heat::has_pair_mechanisms ? l.pair_count : 0);
    double* G = raw(conductance);
    if constexpr (Heat::has_pair_mechanisms)
      parallel_for(backend, l.pair_count, TMS_LAMBDA(std::size_t k) {
        G[k] = Physics::pair_conductance(c, p, l.first[k], l.second[k]);
      });
    return reduce_min(backend, p.size, TMS_LAMBDA(std::size_t ii) {
      (void)G;  // nvcc: capture before use inside if constexpr
      (void)l;
      const int i = static_cast<int>(ii);
      double sum = with_surface ? Physics::surface_conductance(c, p, i) : 0.0;
      if constexpr (Heat::has_pair_mechanisms) {
        for (int k = l.offsets[i]; k < l.offsets[i + 1]; ++k) sum += G[k];
        for (int k = l.reverse_offsets[i]; k < l.reverse_offsets[i + 1]; ++k) sum += G[l.reverse_pairs[k]];
      }
      const double C = Physics::heat_capacity(c, p, i);
      return sum > 0 ? C / sum : HUGE_VAL;
    });
  }
}

}  // namespace tms
