// tms/distributed/gathered_system.hpp: the whole system on rank 0, for observers. Every rank sends
// every field of its owned particles (the derived and output fields too: masses, conductivity, force,
// torque, heat flow); rank 0 places particle g at index g, so its arrays hold what a one-rank
// Simulation's hold, bit for bit, and every observer of tms/analysis/ that reads particles
// (ObservedSimulation: backend(), arrays(), size()) and tms/core/diagnostics.hpp gives the one-rank
// bits when run on it; gathered with its contacts, also those that read the contact list (contact_sums.hpp).
// Costs O(N) memory and traffic on rank 0 per gather: meant for outputs, not steps.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "tms/core/checkpoint.hpp"
#include "tms/core/fields.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/distributed/communicator.hpp"
#include "tms/distributed/ghost_exchange.hpp"
#include "tms/neighbor/verlet_list.hpp"

namespace tms::distributed {

// The contacts of a gathered system: every pair that touches or whose law's state is live, by (i, j),
// as records (i < j, global ids) and as a list (row i: its partners j > i, by j) with each pair's
// state and a live flag, for the observers that read a Simulation's list (tms/analysis/contact_sums.hpp,
// whose sums over contacts do not depend on which other pairs a list holds).
template <class B, class State>
class GatheredContacts {
 public:
  template <class T>
  using vec = typename B::template vector<T>;
  GatheredContacts() = default;
  GatheredContacts(const B& backend, std::vector<ContactRecord<State>> records, std::size_t n) : records_(std::move(records)) {
    std::vector<int> offsets(n + 1, 0), first, second, reverse_offsets(n + 1, 0), reverse(records_.size());
    std::vector<State> states;
    std::vector<unsigned char> live;
    for (const auto& c : records_) {
      ++offsets[static_cast<std::size_t>(c.i) + 1], ++reverse_offsets[static_cast<std::size_t>(c.j) + 1];
      first.push_back(c.i), second.push_back(c.j), states.push_back(c.state), live.push_back(c.active ? 1 : 0);
    }
    for (std::size_t k = 0; k < n; ++k) offsets[k + 1] += offsets[k], reverse_offsets[k + 1] += reverse_offsets[k];
    std::vector<int> at(reverse_offsets.begin(), reverse_offsets.end() - 1);  // pairs by second, stably
    for (std::size_t p = 0; p < records_.size(); ++p) reverse[static_cast<std::size_t>(at[static_cast<std::size_t>(second[p])]++)] = static_cast<int>(p);
    from_host(backend, offsets, offsets_), from_host(backend, first, first_), from_host(backend, second, second_);
    from_host(backend, reverse_offsets, reverse_offsets_), from_host(backend, reverse, reverse_pairs_);
    from_host(backend, states, states_), from_host(backend, live, live_);
  }
  const std::vector<ContactRecord<State>>& records() const { return records_; }
  PairListView view() const {
    return {raw(offsets_), raw(first_), raw(second_), raw(reverse_offsets_), raw(reverse_pairs_), records_.size()};
  }
  const vec<State>& states() const { return states_; }
  const vec<unsigned char>& live() const { return live_; }

 private:
  std::vector<ContactRecord<State>> records_;
  vec<int> offsets_, first_, second_, reverse_offsets_, reverse_pairs_;
  vec<State> states_;
  vec<unsigned char> live_;
};

template <class B, class Storage, class Constants, class State = char>
class GatheredSystem {
 public:
  using backend_type = B;
  using arrays_type = ParticleArrays<B, Storage>;
  using constants_type = Constants;
  using state_type = State;
  using contacts_type = GatheredContacts<B, State>;

  GatheredSystem(B backend, arrays_type arrays, Constants constants, contacts_type contacts = {})
      : backend_(backend), arrays_(std::move(arrays)), constants_(constants), contacts_(std::move(contacts)) {}
  const B& backend() const { return backend_; }
  const arrays_type& arrays() const { return arrays_; }
  std::size_t size() const { return arrays_.size(); }
  const Constants& constants() const { return constants_; }
  ParticleSet particles() const { return arrays_.download(backend_); }
  ParticleSet particle_geometry() const { return arrays_.download_geometry(backend_); }
  // Gathered with contacts (DistributedSimulation::gather(true)); empty otherwise.
  const std::vector<ContactRecord<State>>& contacts() const { return contacts_.records(); }
  const contacts_type& neighbor_list() const { return contacts_; }  // view(): the contacts as a list
  const auto& contact_states() const { return contacts_.states(); }
  const auto& contact_active() const { return contacts_.live(); }
  static TMS_HD TMS_INLINE bool contact_live(unsigned char flag) { return flag != 0; }

 private:
  B backend_;
  arrays_type arrays_;
  Constants constants_;
  contacts_type contacts_;
};

// Every field of the particles marked owned in `view` (local index k has global id ids[k]), as rank 0's
// arrays of `total` particles in global-id order; an empty arrays object elsewhere. The owned particles
// are packed by a backend loop into a backend buffer and staged through the host (a CUDA rank's arrays
// live on its GPU; MPI sees host buffers). Collective.
template <class B, class Storage, class View>
ParticleArrays<B, Storage> gather_arrays(const Communicator& comm, const B& backend, const View& view,
                                         const std::vector<long long>& ids, const std::vector<unsigned char>& owned,
                                         std::size_t total) {
  using Arrays = ParticleArrays<B, Storage>;
  using packer = FieldPacker<typename Arrays::fields>;
  constexpr std::size_t fields = packer::width, width = 1 + fields;
  std::vector<int> selected;
  for (std::size_t k = 0; k < ids.size(); ++k)
    if (owned[k]) selected.push_back(static_cast<int>(k));
  typename B::template vector<int> on_backend;
  typename B::template vector<double> packed(selected.size() * fields);
  from_host(backend, selected, on_backend);
  const int* sel = raw(on_backend);
  double* out_buffer = raw(packed);
  parallel_for(backend, selected.size(), TMS_LAMBDA(std::size_t s) { packer::pack(view, sel[s], out_buffer + s * fields); });
  const std::vector<double> staged = to_host(backend, packed);
  std::vector<double> mine(selected.size() * width);
  for (std::size_t s = 0; s < selected.size(); ++s) {
    mine[s * width] = static_cast<double>(ids[static_cast<std::size_t>(selected[s])]);
    std::copy(staged.begin() + static_cast<std::ptrdiff_t>(s * fields), staged.begin() + static_cast<std::ptrdiff_t>((s + 1) * fields),
              mine.begin() + static_cast<std::ptrdiff_t>(s * width + 1));
  }
  const std::vector<double> all = comm.gather(mine);
  Arrays out;
  if (!comm.root()) return out;
  if (all.size() != total * width)
    throw std::logic_error("tms::distributed: gathered " + std::to_string(all.size() / width) + " particles of " +
                           std::to_string(total));
  // Per field: its values in id order on the host, then one upload (into the stored type).
  std::size_t c = 1;
  for_each_field(typename Arrays::fields{}, [&](auto f) {
    using F = decltype(f);
    using T = typename F::value_type;
    std::vector<T> host(total);
    for (std::size_t k = 0; k < total; ++k) {
      const double* r = all.data() + k * width;
      host[static_cast<std::size_t>(r[0])] = get_components<T>(r + c);
    }
    out.template upload<F>(backend, host);
    c += components_v<T>;
  });
  return out;
}

}  // namespace tms::distributed
