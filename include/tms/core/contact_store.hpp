// tms/core/contact_store.hpp: every listed pair's contact state and flag on the backend, kept in the
// neighbour list's order and carried across its rebuilds by pair (i, j), so that results do not
// depend on when the list was built. Also the host's view of the contacts (records, and restoring
// them from a checkpoint).
#pragma once

#include <cstddef>
#include <vector>

#include "tms/concepts.hpp"
#include "tms/core/checkpoint.hpp"
#include "tms/core/vec3.hpp"
#include "tms/neighbor/verlet_list.hpp"

namespace tms {

template <Backend B, class Physics>
struct ContactStore {
  using state_type = typename Physics::state_type;
  template <class T>
  using vec = typename B::template vector<T>;

  vec<state_type> state;     // per listed pair: the law's history (valid where the flag is live)
  vec<unsigned char> flag;   // per listed pair: StepPhysics::live_flag, damped_flag, heat_only_flag or 0
  vec<int> map;              // the last rebuild's map from new pairs to old ones
  vec<double> conductance;   // per listed pair: G_ij of this step [W/K] (heat sub-stepping only)

  std::size_t memory_bytes() const { return allocated_bytes(state, flag, map, conductance); }

  // At the start of a run: every pair on which the law acts gets initial_state(..., at_start = true).
  template <class List, class View>
  void start(const B& backend, const List& list, const View& p, const typename Physics::Constants& c) {
    const std::size_t np = list.pair_count();
    vec<state_type> new_state(np);
    vec<unsigned char> new_flag(np);
    state_type* ns = raw(new_state);
    unsigned char* nf = raw(new_flag);
    const PairListView l = list.view();
    parallel_for(backend, np, TMS_LAMBDA(std::size_t k) {
      state_type s;
      const bool live = Physics::start_contact(c, p, l.first[k], l.second[k], s);
      ns[k] = s;
      nf[k] = live ? Physics::live_flag : static_cast<unsigned char>(0);
    });
    state.swap(new_state);
    flag.swap(new_flag);
  }

  // After a rebuild: each pair of the new list takes its old state, new pairs start untouched.
  template <class List>
  void carry_over(const B& backend, const List& list) {
    const std::size_t np = list.pair_count();
    vec<state_type> new_state(np);
    vec<unsigned char> new_flag(np);
    state_type* ns = raw(new_state);
    unsigned char* nf = raw(new_flag);
    list.match_previous(backend, map);
    const int* m = raw(map);
    const state_type* os = raw(state);
    const unsigned char* of = raw(flag);
    parallel_for(backend, np, TMS_LAMBDA(std::size_t k) {
      const int q = m[k];
      ns[k] = q >= 0 ? os[q] : state_type{};
      nf[k] = q >= 0 ? of[q] : static_cast<unsigned char>(0);
    });
    state.swap(new_state);
    flag.swap(new_flag);
  }

  // Sets the state of the listed contacts (pairs not in the current neighbour list are ignored: they
  // are farther apart than the skin, so not in contact); every other pair becomes untouched.
  template <class List>
  void restore(const B& backend, const List& list, const std::vector<ContactRecord<state_type>>& records) {
    const auto first = to_host(backend, list.first()), second = to_host(backend, list.second());
    const auto offsets = to_host(backend, list.offsets());
    std::vector<state_type> st(first.size());
    std::vector<unsigned char> fl(first.size(), 0);
    for (const auto& c : records) {
      if (c.i < 0 || static_cast<std::size_t>(c.i) + 1 >= offsets.size()) continue;
      for (int k = offsets[c.i]; k < offsets[c.i + 1]; ++k)
        if (second[k] == c.j) {
          st[k] = c.state;
          fl[k] = c.active ? Physics::live_flag : 0;
        }
    }
    from_host(backend, st, state);
    from_host(backend, fl, flag);
  }

  // Every listed pair as the host sees it (overlap from the given positions and radii).
  template <class List>
  std::vector<ContactRecord<state_type>> records(const B& backend, const List& list, const std::vector<Vec3>& x,
                                                 const std::vector<double>& r) const {
    const auto first = to_host(backend, list.first()), second = to_host(backend, list.second());
    const auto st = to_host(backend, state);
    const auto fl = to_host(backend, flag);
    std::vector<ContactRecord<state_type>> out(first.size());
    for (std::size_t p = 0; p < first.size(); ++p) {
      const int i = first[p], j = second[p];
      out[p] = {i, j, r[i] + r[j] - norm(x[j] - x[i]), Physics::is_live(fl[p]), st[p]};
    }
    return out;
  }
};

}  // namespace tms
