// tms/core/materials.hpp: several materials in one Simulation (a mixture of two powders, a part on a
// substrate). Each particle carries a material id (ParticleSet::material, 0 .. N-1); a contact law's
// parameters are chosen per unordered pair of materials from a table built and mixed on the host, the
// per-type-pair parameters of HOOMD-blue's pair potentials. Per-material thermal properties are the
// heat model's (tms::PerMaterial in tms/thermal/properties.hpp), the densities the config's
// (SimulationConfig::material_densities).
//
//   using Sim = tms::Simulation<tms::OpenMP, tms::HertzMindlin, tms::Materials<2>>;
//   tms::PairTable<tms::HertzMindlin::Params, 2> laws = tms::PairTable<...>::mixed([&](int a, int b) {
//     return tms::HertzMindlin::make(E[a], nu[a], E[b], nu[b], e, mu); });
//   Sim sim(backend, particles, laws, {}, config);
//
// With one material (the default, tms::SingleMaterial) the law's parameters are captured by value as
// before and no material id is read in the step.
#pragma once

#include <concepts>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "tms/config.hpp"

namespace tms {

// The materials policy of a Simulation: particles carry material ids in [0, N).
template <int N>
struct Materials {
  static_assert(N >= 1 && N <= 16, "tms::Materials<N>: N must be in [1, 16]");
  static constexpr int count = N;
};
using SingleMaterial = Materials<1>;

template <class M>
concept MaterialsPolicy = requires { { M::count } -> std::convertible_to<int>; } && std::same_as<M, Materials<M::count>>;

// Index of the unordered pair (a, b) of N materials in a packed upper triangle (a <= b row by row).
template <int N>
TMS_HD TMS_INLINE constexpr int material_pair_index(int a, int b) {
  const int lo = a < b ? a : b, hi = a < b ? b : a;
  return lo * N - lo * (lo - 1) / 2 + (hi - lo);
}

// Parameters P for every unordered pair of N materials (host side). Implicitly made from one P: every
// pair the same.
template <class P, int N>
struct PairTable {
  static_assert(N >= 1 && N <= 16, "tms::PairTable<P, N>: N must be in [1, 16]");
  static constexpr int materials = N;
  static constexpr int size = N * (N + 1) / 2;
  P entries[size]{};

  PairTable() = default;
  PairTable(const P& every_pair) {  // NOLINT: implicit, so that one Params serves every pair
    for (auto& e : entries) e = every_pair;
  }
  // mix(a, b) -> P for each a <= b.
  template <class Mix>
  static PairTable mixed(Mix&& mix) {
    PairTable t;
    for (int a = 0; a < N; ++a)
      for (int b = a; b < N; ++b) t.entries[material_pair_index<N>(a, b)] = mix(a, b);
    return t;
  }
  P& at(int a, int b) {
    check(a), check(b);
    return entries[material_pair_index<N>(a, b)];
  }
  const P& at(int a, int b) const {
    check(a), check(b);
    return entries[material_pair_index<N>(a, b)];
  }
  void set(int a, int b, const P& p) { at(a, b) = p; }

 private:
  static void check(int m) {
    if (m < 0 || m >= N)
      throw std::out_of_range("tms::PairTable: material " + std::to_string(m) + " is out of range; allowed: 0 to " +
                              std::to_string(N - 1));
  }
};

// How kernels reach the pair's parameters: by value for one material, through a table in backend
// memory for several (a table of by-value parameters indexed at run time would be copied to each
// thread's local memory on a GPU).
template <class P, int N>
struct PairParameters {
  const P* table;
  TMS_HD TMS_INLINE const P& operator()(int a, int b) const { return table[material_pair_index<N>(a, b)]; }
};
template <class P>
struct PairParameters<P, 1> {
  P only;
  TMS_HD TMS_INLINE const P& operator()(int, int) const { return only; }
};

}  // namespace tms
