// tms/distributed/gathered_system.hpp: the whole system on rank 0, for observers. Every rank sends
// every field of its owned particles (the derived and output fields too: masses, conductivity, force,
// torque, heat flow); rank 0 places particle g at index g, so its arrays hold what a one-rank
// Simulation's hold, bit for bit, and every observer of tms/analysis/ that reads particles
// (ObservedSimulation: backend(), arrays(), size()) and tms/core/diagnostics.hpp gives the one-rank
// bits when run on it. Costs O(N) memory and traffic on rank 0 per gather: meant for outputs, not steps.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "tms/core/fields.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/distributed/communicator.hpp"
#include "tms/distributed/ghost_exchange.hpp"

namespace tms::distributed {

template <class B, class Storage, class Constants>
class GatheredSystem {
 public:
  using backend_type = B;
  using arrays_type = ParticleArrays<B, Storage>;
  using constants_type = Constants;

  GatheredSystem(B backend, arrays_type arrays, Constants constants)
      : backend_(backend), arrays_(std::move(arrays)), constants_(constants) {}
  const B& backend() const { return backend_; }
  const arrays_type& arrays() const { return arrays_; }
  std::size_t size() const { return arrays_.size(); }
  const Constants& constants() const { return constants_; }
  ParticleSet particles() const { return arrays_.download(backend_); }

 private:
  B backend_;
  arrays_type arrays_;
  Constants constants_;
};

// Every field of the particles marked owned in `view` (local index k has global id ids[k]), as rank 0's
// arrays of `total` particles in global-id order; an empty arrays object elsewhere. Collective.
template <class B, class Storage, class View>
ParticleArrays<B, Storage> gather_arrays(const Communicator& comm, const B& backend, const View& view,
                                         const std::vector<long long>& ids, const std::vector<unsigned char>& owned,
                                         std::size_t total) {
  using Arrays = ParticleArrays<B, Storage>;
  using packer = FieldPacker<typename Arrays::fields>;
  constexpr std::size_t width = 1 + packer::width;
  std::vector<double> mine;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (!owned[k]) continue;
    const std::size_t at = mine.size();
    mine.resize(at + width);
    mine[at] = static_cast<double>(ids[k]);
    packer::pack(view, static_cast<int>(k), mine.data() + at + 1);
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
