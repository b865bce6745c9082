// tms/distributed/migration.hpp: the traffic of one migration. Every rank sends each particle it owns
// (its state, as a record keyed by its global id) to every rank that holds it under the new slabs, as
// owner or as ghost; each live contact goes with its pair (from the owner of its first particle to every
// holder of that particle, kept where both particles are) and each (particle, wall) contact with its
// particle. What a rank receives becomes the checkpoint its Simulation is rebuilt from: its particles in
// global-id order (local index k is global id ids[k]) and their contacts in local indices. Also the
// contacts' way back: every rank's on rank 0, listed as a one-rank Simulation's checkpoint lists them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "tms/core/checkpoint.hpp"
#include "tms/core/particles.hpp"
#include "tms/distributed/communicator.hpp"
#include "tms/distributed/particle_records.hpp"
#include "tms/distributed/slab_decomposition.hpp"

namespace tms::distributed {

template <class State>
struct Migration {
  Checkpoint<State> checkpoint;  // particles, contacts and wall contacts (the clock and the walls' motion: the caller's)
  std::vector<long long> ids;    // local index -> global id, ascending
  std::size_t arrived = 0;       // particles this rank now owns that another rank owned
};

namespace detail {
// The position in `ids` (ascending) of global id `id`, or -1.
inline std::ptrdiff_t find_id(const std::vector<long long>& ids, long long id) {
  const auto it = std::lower_bound(ids.begin(), ids.end(), id);
  return it != ids.end() && *it == id ? it - ids.begin() : -1;
}
}  // namespace detail

// Sends particles `mine` of `source` (global ids `ids`, ascending; only mine are read), the contacts
// whose first particle and the wall contacts whose particle is among them, to their holders under
// `slabs`; returns what this rank received. Collective.
template <class Storage, class State>
Migration<State> migrate(const Communicator& comm, const SlabDecomposition& slabs, const ParticleSet& source,
                         const std::vector<std::size_t>& mine, const std::vector<long long>& ids,
                         const std::vector<ContactPacket<State>>& contacts, const std::vector<WallPacket<State>>& walls) {
  using records = ParticleRecords<Storage>;
  const int ranks = comm.size(), me = comm.rank(), axis = slabs.axis();
  std::vector<std::vector<double>> to(ranks);
  std::vector<std::vector<ContactPacket<State>>> contacts_to(ranks);
  std::vector<std::vector<WallPacket<State>>> walls_to(ranks);
  int first = 0, last = 0;
  for (std::size_t k : mine) {
    slabs.holders(along(source.position[k], axis), first, last);
    for (int r = first; r < last; ++r) records::append(to[r], ids[k], source, k);
  }
  // Each packet to every holder of the particle it is keyed by.
  auto route = [&](long long id, auto& out, const auto& packet) {
    const std::ptrdiff_t at = detail::find_id(ids, id);
    if (at < 0) return;
    slabs.holders(along(source.position[static_cast<std::size_t>(at)], axis), first, last);
    for (int r = first; r < last; ++r) out[r].push_back(packet);
  };
  for (const auto& c : contacts) route(c.first, contacts_to, c);
  for (const auto& w : walls) route(w.particle, walls_to, w);
  std::vector<std::size_t> from;
  const std::vector<double> arrived = comm.exchange(to, &from);
  const std::vector<ContactPacket<State>> contacts_here = comm.exchange(contacts_to);
  const std::vector<WallPacket<State>> walls_here = comm.exchange(walls_to);

  Migration<State> m;
  for (int r = 0; r < ranks; ++r)
    for (std::size_t q = from[r]; r != me && q < from[r + 1]; q += records::width)
      m.arrived += slabs.owner(along(Vec3{arrived[q + 1], arrived[q + 2], arrived[q + 3]}, axis)) == me;
  Checkpoint<State>& cp = m.checkpoint;
  cp.particles = records::read(arrived, m.ids);
  for (const auto& c : contacts_here) {
    const std::ptrdiff_t i = detail::find_id(m.ids, c.first), j = detail::find_id(m.ids, c.second);
    if (i >= 0 && j >= 0) cp.contacts.push_back({static_cast<int>(i), static_cast<int>(j), c.overlap, true, c.state});
  }
  for (const auto& w : walls_here) {
    WallContactRecord<State> r = w.record;
    r.particle = static_cast<int>(detail::find_id(m.ids, w.particle));
    cp.wall_contacts.push_back(r);
  }
  return m;
}

// Every rank's contacts (each pair once over the ranks) on rank 0, by (i, j) as one rank lists them;
// empty elsewhere. Collective.
template <class State>
std::vector<ContactRecord<State>> gather_contacts(const Communicator& comm, const std::vector<ContactPacket<State>>& mine) {
  std::vector<ContactPacket<State>> all = comm.gather(mine);
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first != b.first ? a.first < b.first : a.second < b.second; });
  std::vector<ContactRecord<State>> out;
  for (const auto& c : all) out.push_back({static_cast<int>(c.first), static_cast<int>(c.second), c.overlap, c.live != 0, c.state});
  return out;
}
// Every rank's (particle, wall) contacts of its owned particles on rank 0, in a one-rank Simulation's
// slot order (the wall's row: its kind, then its index in the kind; then the particle); empty elsewhere.
template <class State, class WallSet>
std::vector<WallContactRecord<State>> gather_wall_contacts(const Communicator& comm, const std::vector<WallPacket<State>>& mine,
                                                           const WallSet& walls) {
  std::vector<WallPacket<State>> all = comm.gather(mine);
  const auto slot = [&](const WallPacket<State>& p) {
    return std::pair(std::pair(walls.kind(p.record.wall), walls.index_in_kind(p.record.wall)), p.particle);
  };
  std::sort(all.begin(), all.end(), [&](const auto& a, const auto& b) { return slot(a) < slot(b); });
  std::vector<WallContactRecord<State>> out;
  for (const auto& p : all) {
    out.push_back(p.record);
    out.back().particle = static_cast<int>(p.particle);
  }
  return out;
}

}  // namespace tms::distributed
