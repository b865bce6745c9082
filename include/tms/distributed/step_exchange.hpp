// tms/distributed/step_exchange.hpp: the hooks (tms/core/step_hooks.hpp) that a rank's Simulation
// calls inside its step, so that the parts of a step that need the whole system see it:
//
//   heat_limit            the stable heat step, the minimum over the ranks (exact and order-free: a
//                         ghost's limit, from incomplete sums, is never below its true one), so that every
//                         rank takes the same number of heat sub-steps, and the same "one whole step"
//                         decision, as one rank does
//   between_heat_substeps the ghosts' temperatures refreshed from their owners (8 B per ghost), so that the
//                         next sub-step reads on every rank what one rank reads
//   particle_sum          sum_i f(i) with a plain Simulation's bits: each rank evaluates f on its owned
//                         particles, rank 0 places the values at their global ids (every value that is not
//                         +0.0 travels; the others are +0.0 in one rank's array too) and runs the backend's
//                         reduce_sum over the N of them, the one-rank reduction over the one-rank data; the
//                         sum is broadcast. O(N) on rank 0 per call (a punch's load: one per step)
//
// A failure on some ranks before a collective of the step: each of the step's collectives starts with
// a check-in, one reduction of "has a rank failed"; a rank whose own part threw before its first
// check-in makes that check-in from its handler (fail()), the others then throw PeerFailed out of their
// step, and DistributedSimulation::step settles (every rank throws, with the failing rank's message).
// After the first check-in nothing in a step throws on some ranks only (the heat step errors and a
// punch's chatter come from reduced values: every rank throws the same).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tms/config.hpp"
#include "tms/distributed/communicator.hpp"
#include "tms/distributed/ghost_exchange.hpp"

namespace tms::distributed {

// Thrown out of a rank's step when another rank has failed (no std::exception: only the layer catches it).
struct PeerFailed {};

template <class B, class Storage>
class StepExchange {
 public:
  template <class T>
  using vec = typename B::template vector<T>;

  // ghosts: null outside a step (the walls' reports need no refresh).
  StepExchange(const Communicator& comm, const B& backend, GhostExchange<B, Storage>* ghosts, const std::vector<long long>& ids,
               const std::vector<unsigned char>& owned, std::size_t total)
      : comm_(comm), backend_(backend), ghosts_(ghosts), ids_(ids), owned_(owned), total_(total) {}

  double heat_limit(double local) {
    check_in(false);
    return comm_.min(local);
  }
  template <class Arrays>
  void between_heat_substeps(Arrays& particles) {
    ghosts_->refresh_temperatures(comm_, backend_, particles.view());
  }
  template <class F>
  double particle_sum(const B& backend, std::size_t n, F f) {
    check_in(false);
    values_.resize(n);
    double* v = raw(values_);
    parallel_for(backend, n, TMS_LAMBDA(std::size_t i) { v[i] = f(i); });
    const std::vector<double> host = to_host(backend, values_);
    std::vector<Term> mine;
    for (std::size_t k = 0; k < n; ++k)
      if (owned_[k] && std::bit_cast<std::uint64_t>(host[k]) != 0) mine.push_back({ids_[k], host[k]});
    const std::vector<Term> all = comm_.gather(mine);
    double sum = 0.0;
    if (comm_.root()) {
      std::vector<double> dense(total_, 0.0);
      for (const Term& t : all) dense[static_cast<std::size_t>(t.id)] = t.value;
      from_host(backend, dense, dense_);
      const double* d = raw(dense_);
      sum = reduce_sum(backend, total_, TMS_LAMBDA(std::size_t i) { return d[i]; });
    }
    return comm_.broadcast_value(sum);
  }

  // This rank's part of the step threw. `collectives`: whether the step makes any (heat sub-steps, a
  // punch); if it had not reached the first, it joins it now, so that no rank waits there.
  void fail(bool collectives) {
    if (collectives && check_ins_ == 0) check_in(true);
  }

 private:
  struct Term {
    long long id;
    double value;
  };
  void check_in(bool failed) {
    ++check_ins_;
    const int any = comm_.max(std::vector<int>{failed ? 1 : 0})[0];
    if (any && !failed) throw PeerFailed{};
  }

  const Communicator& comm_;
  const B& backend_;
  GhostExchange<B, Storage>* ghosts_;
  const std::vector<long long>& ids_;
  const std::vector<unsigned char>& owned_;
  std::size_t total_;
  int check_ins_ = 0;
  vec<double> values_, dense_;
};

}  // namespace tms::distributed
