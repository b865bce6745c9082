// tms/distributed/ghost_exchange.hpp: the ghost refresh. After every step each rank sends the new
// state of its owned particles that other ranks hold as ghosts, and overwrites its own ghosts with
// what their owners send, so that the next step's pairs read on every rank exactly the values the
// owner computed. Refreshed: what a step writes and the next step reads (position, velocity, spin,
// temperature, conductivity) and every user field of the storage; 88 B per ghost without user fields.
//
// The plan (who sends which local particles to whom) is made at each redistribution: both sides list
// the particles in global-id order, so the n-th value sent is the n-th ghost received. Packing and
// unpacking are backend loops into a backend buffer, staged through the host for MPI. Between heat
// sub-steps (tms::HeatSubsteps) only the temperatures are refreshed: 8 B per ghost.
#pragma once

#include <cstddef>
#include <vector>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/core/fields.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/distributed/communicator.hpp"
#include "tms/distributed/particle_records.hpp"
#include "tms/distributed/slab_decomposition.hpp"

namespace tms::distributed {

// Packs and unpacks the fields of List of one particle of a view as doubles.
template <class List>
struct FieldPacker;
template <class... F>
struct FieldPacker<FieldList<F...>> {
  static constexpr std::size_t width = record_width_v<FieldList<F...>>;
  template <class View>
  static TMS_HD TMS_INLINE void pack(const View& p, int i, double* out) {
    std::size_t c = 0;
    ((put_components(static_cast<typename F::value_type>(p.template get<F>()[i]), out + c),
      c += components_v<typename F::value_type>),
     ...);
  }
  template <class View>
  static TMS_HD TMS_INLINE void unpack(const View& p, int i, const double* in) {
    std::size_t c = 0;
    ((p.template get<F>()[i] = get_components<typename F::value_type>(in + c), c += components_v<typename F::value_type>), ...);
  }
};

// The fields a ghost refresh carries for a storage policy.
template <class Storage>
using ghost_fields_t = concat_fields_t<FieldList<field::Position, field::Velocity, field::AngularVelocity,
                                                 field::Temperature, field::Conductivity>,
                                       typename Storage::extra_fields>;

template <class B, class Storage>
class GhostExchange {
 public:
  using packer = FieldPacker<ghost_fields_t<Storage>>;
  using temperature_packer = FieldPacker<FieldList<field::Temperature>>;
  static constexpr std::size_t width = packer::width;
  template <class T>
  using vec = typename B::template vector<T>;

  // send[r]: the local indices (owned, in id order) whose state rank r needs; receive[r]: the local
  // indices of the ghosts rank r owns (in id order). Both have one list per rank.
  void plan(const B& backend, const std::vector<std::vector<int>>& send, const std::vector<std::vector<int>>& receive) {
    peers_.clear();
    send_offset_.assign(1, 0);
    receive_offset_.assign(1, 0);
    std::vector<int> send_index, receive_index;
    for (std::size_t r = 0; r < send.size(); ++r) {
      if (send[r].empty() && receive[r].empty()) continue;
      peers_.push_back(static_cast<int>(r));
      send_index.insert(send_index.end(), send[r].begin(), send[r].end());
      receive_index.insert(receive_index.end(), receive[r].begin(), receive[r].end());
      send_offset_.push_back(send_index.size());
      receive_offset_.push_back(receive_index.size());
    }
    from_host(backend, send_index, send_index_);
    from_host(backend, receive_index, receive_index_);
    full_.size(send_offset_, receive_offset_, packer::width);
    temperature_.size(send_offset_, receive_offset_, temperature_packer::width);
  }

  // The plan of a rank `me` under `slabs`: each owned particle (owned[k], at x[k]) to every other rank
  // that holds it, each ghost from its owner.
  void plan(const B& backend, const SlabDecomposition& slabs, const std::vector<Vec3>& x, const std::vector<unsigned char>& owned,
            int me) {
    std::vector<std::vector<int>> send(static_cast<std::size_t>(slabs.ranks())), receive(send.size());
    int first = 0, last = 0;
    owned_ = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double a = along(x[k], slabs.axis());
      if (owned[k]) {
        ++owned_;
        slabs.holders(a, first, last);
        for (int r = first; r < last; ++r)
          if (r != me) send[static_cast<std::size_t>(r)].push_back(static_cast<int>(k));
      } else {
        receive[static_cast<std::size_t>(slabs.owner(a))].push_back(static_cast<int>(k));
      }
    }
    plan(backend, send, receive);
  }

  // Sends the owned particles' state and overwrites the ghosts with their owners'. Collective over the
  // peers of the plan.
  template <class View>
  void refresh(const Communicator& comm, const B& backend, const View& p) {
    exchange<packer>(full_, comm, backend, p);
  }
  // The temperatures only (8 B per ghost): between heat sub-steps (tms::HeatSubsteps), which read no
  // other field of a partner.
  template <class View>
  void refresh_temperatures(const Communicator& comm, const B& backend, const View& p) {
    exchange<temperature_packer>(temperature_, comm, backend, p);
  }

  const std::vector<int>& peers() const { return peers_; }
  std::size_t ghosts() const { return receive_index_.size(); }
  std::size_t owned() const { return owned_; }  // owned particles, by the last plan from slabs
  std::size_t sent() const { return send_index_.size(); }
  // Bytes one refresh sends from this rank.
  std::size_t bytes_per_refresh() const { return send_index_.size() * width * sizeof(double); }

  // The buffers of one kind of refresh (w doubles per particle). (Public, as exchange: nvcc's extended
  // lambdas may not live in a function whose signature names a private type.)
  struct Channel {
    vec<double> send, receive;
    std::vector<double> host_send, host_receive;
    std::vector<std::size_t> send_scaled, receive_scaled;
    void size(const std::vector<std::size_t>& so, const std::vector<std::size_t>& ro, std::size_t w) {
      send.resize(so.back() * w);
      receive.resize(ro.back() * w);
      send_scaled = so, receive_scaled = ro;
      for (auto& o : send_scaled) o *= w;
      for (auto& o : receive_scaled) o *= w;
    }
  };

  // One refresh of a channel (public: nvcc's extended lambdas may not live in private members).
  template <class Packer, class View>
  void exchange(Channel& ch, const Communicator& comm, const B& backend, const View& p) {
    constexpr std::size_t w = Packer::width;
    const int* si = raw(send_index_);
    const int* ri = raw(receive_index_);
    double* sb = raw(ch.send);
    parallel_for(backend, send_index_.size(), TMS_LAMBDA(std::size_t s) { Packer::pack(p, si[s], sb + s * w); });
    ch.host_send = to_host(backend, ch.send);
    ch.host_receive.resize(ch.receive.size());
    comm.neighbour_exchange(peers_, ch.host_send.data(), ch.send_scaled, ch.host_receive.data(), ch.receive_scaled);
    from_host(backend, ch.host_receive, ch.receive);
    const double* rb = raw(ch.receive);
    parallel_for(backend, receive_index_.size(), TMS_LAMBDA(std::size_t s) { Packer::unpack(p, ri[s], rb + s * w); });
  }

 private:
  std::vector<int> peers_;
  std::vector<std::size_t> send_offset_, receive_offset_;
  vec<int> send_index_, receive_index_;
  Channel full_, temperature_;
  std::size_t owned_ = 0;
};

}  // namespace tms::distributed
