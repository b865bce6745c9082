// tms/schedule/gather.hpp: the gather schedule. A pass over the listed pairs evaluates each pair once
// and stores its result (force, torque term, heat, damping) per pair; a pass over particles gathers
// them and integrates. Fewest floating-point operations, the most memory traffic (64 B per touching
// pair written and read twice, 48 B more for a damped one: its damping tensor): the host default.
// Launch: the LaunchShape of both passes (CUDA reads it, host backends ignore it).
#pragma once

#include <cstddef>

#include "tms/concepts.hpp"
#include "tms/core/contact_store.hpp"
#include "tms/core/detail/two_lanes.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/neighbor/verlet_list.hpp"
#include "tms/schedule/schedule.hpp"

namespace tms {

template <class Launch = LaunchShape<>>
struct BasicGatherSchedule {
  static constexpr bool fused = false;
  static constexpr const char* name = "gather";
  using launch = Launch;

  template <class Physics, class B, class Storage>
  class engine {
   public:
    using Arrays = ParticleArrays<B, Storage>;
    using Contacts = ContactStore<B, Physics>;
    using state_type = typename Physics::state_type;
    using PairAction = typename Physics::PairAction;
    using PairActionExplicit = typename Physics::PairActionExplicit;
    using PairDashpot = typename Physics::PairDashpot;
    using PairOverlap = typename Physics::PairOverlap;
    using Constants = typename Physics::Constants;
    static constexpr bool implicit = Physics::implicit;
    template <class T>
    using vec = typename B::template vector<T>;
    // A stored action on a cache line of its own where it fits one (64 B without a couple): the particle
    // pass reads the transposed rows' actions in scattered order, one line each instead of two.
    struct alignas(sizeof(PairActionExplicit) <= 64 ? 64 : alignof(PairActionExplicit)) StoredAction : PairActionExplicit {};

    void resize(std::size_t particles, std::size_t pairs) {
      (void)particles;
      pair_action_.resize(pairs);
      if constexpr (implicit) pair_dashpot_.resize(pairs);
    }
    std::size_t memory_bytes() const { return allocated_bytes(pair_action_, pair_dashpot_, velocity_next_); }

    void step(const B& backend, Arrays& particles, Contacts& contacts, const PairListView& list, const Constants& c) {
      pair_pass(backend, particles, contacts, list, c);
      particle_pass(backend, particles, contacts, list, c);
    }

    // Pass 1: every listed pair once; results stored per pair. The pair body comes whole (with the skip
    // of open pairs) and in stages (a block's overlaps, the open pairs settled, then the acting pairs);
    // host backends run the stages over blocks of pairs (tms/core/execution.hpp: parallel_for_staged),
    // where the block's overlaps are computed two pairs at a time (StepPhysics::pair_overlaps), their
    // independent square roots and divisions overlap in the core, and no branch is taken per open pair
    // (a third of the listed pairs, at random: the skip's branch cost more than it saved).
    void pair_pass(const B& backend, const Arrays& particles, Contacts& contacts, const PairListView& l, const Constants& c) {
      const auto p = particles.view();
      state_type* st = raw(contacts.state);
      unsigned char* act = raw(contacts.flag);
      StoredAction* out = raw(pair_action_);
      PairDashpot* out_dashpot = implicit ? raw(pair_dashpot_) : nullptr;
      double* G = Physics::stores_conductance ? raw(contacts.conductance) : nullptr;
      parallel_for_staged<PairOverlap>(
          backend, pair_balance_, l.pair_count,
          TMS_LAMBDA(std::size_t k) {
            PairAction a;
            state_type s = st[k];
            const unsigned char f = Physics::evaluate_pair(c, p, l.first[k], l.second[k], Physics::is_live(act[k]), s, a);
            store_pair(k, f, s, a, st, act, out, out_dashpot, G);
          },
          TMS_LAMBDA(std::size_t k0, std::size_t m, PairOverlap* near) { Physics::pair_overlaps(p, l.first, l.second, k0, m, near); },
          TMS_LAMBDA(std::size_t k, const PairOverlap& near) -> bool {
            // An open pair is settled here, without a branch: what store_pair writes for it (flag 0,
            // G_ij = 0); an acting pair keeps its flag (its second stage reads it) and gets its G_ij there.
            (void)G;  // nvcc: capture before use inside if constexpr
            const bool acts = Physics::may_act(c, near.overlap);
            act[k] = static_cast<unsigned char>(act[k] & (0u - static_cast<unsigned>(acts)));
            if constexpr (Physics::stores_conductance) G[k] = 0.0;
            return acts;
          },
          TMS_LAMBDA(std::size_t k, const PairOverlap& near) {
            typename Physics::geometry_type g;
            g.normal = near.normal;
            g.distance = near.distance;
            g.radius_i = near.radius_i;
            g.radius_j = near.radius_j;
            g.overlap = near.overlap;
            PairAction a;
            state_type s = st[k];
            const unsigned char f =
                Physics::evaluate_overlapping(c, p, l.first[k], l.second[k], Physics::is_live(act[k]), s, a, g);
            store_pair(k, f, s, a, st, act, out, out_dashpot, G);
          },
          Launch{});
    }

    // Stores pair k's new state and action and its flag: 0 open, live, damped (or heat only); and its
    // conductance G_ij where heat is sub-stepped.
    static TMS_HD TMS_INLINE void store_pair(std::size_t k, unsigned char outcome, const state_type& s,
                                             const PairAction& a, state_type* st, unsigned char* act,
                                             StoredAction* out, PairDashpot* out_dashpot, double* G) {
      (void)out_dashpot;
      if constexpr (Physics::stores_conductance) G[k] = outcome != 0 ? a.heat : 0.0;
      else (void)G;
      unsigned char flag = 0;
      if (outcome != 0) {
        if (outcome == Physics::live_flag) st[k] = s;
        static_cast<PairActionExplicit&>(out[k]) = a;  // the common part
        flag = outcome;
        if constexpr (implicit)
          if (a.normal_damping != 0.0 || a.tangential_damping != 0.0) {  // elastic pairs add no dashpot
            out_dashpot[k] = Physics::dashpot_of(a);
            flag = Physics::damped_flag;
          }
      }
      act[k] = flag;
    }

    // Adds pair k's stored action to a particle's sums (Physics::add_pair, from the stored parts: the common
    // record, and the dashpot's tensor where the pair is damped).
    template <class Sums, class VelocityPointer>
    static TMS_HD TMS_INLINE void add_stored(Sums& sum, bool is_first, double R,
                                             const StoredAction* stored, const PairDashpot* dashpot,
                                             const unsigned char* flag, int k, const VelocityPointer& velocity, int other) {
      Physics::add_pair_common(sum, is_first, R, stored[k]);
      if constexpr (implicit) {
        if (flag[k] == Physics::damped_flag) Physics::add_dashpot(sum, dashpot[k], velocity, other);
      } else {
        (void)dashpot, (void)flag, (void)velocity, (void)other;
      }
    }

    // Pass 2: every particle gathers its stored pair results and is integrated.
    void particle_pass(const B& backend, Arrays& particles, Contacts& contacts, const PairListView& l, const Constants& c) {
      const typename Arrays::view_type p = particles.view();
      const StoredAction* stored = raw(pair_action_);
      const PairDashpot* stored_dashpot = implicit ? raw(pair_dashpot_) : nullptr;
      const unsigned char* touching = raw(contacts.flag);  // set by pair_pass this step: open pairs add nothing
      // Implicit damping reads the neighbours' old velocities, so the new ones go to a second array.
      if constexpr (implicit) velocity_next_.resize(p.size);
      auto* v_next = implicit ? raw(velocity_next_) : nullptr;
      parallel_for_balanced(backend, particle_balance_, p.size, TMS_LAMBDA(std::size_t ii) {
        (void)v_next;  // nvcc: capture before use inside if constexpr
        const int i = static_cast<int>(ii);
        const double R = p.radius[i];
        typename Physics::ParticleSums sum = Physics::start_sums(c, p, i);
#if TMS_TWO_LANES  // host cores: x and y of each sum in the lanes of one register (the same bits)
        auto lanes = Physics::pack(sum);
#else
        auto& lanes = sum;
#endif
        for (int k = l.offsets[i]; k < l.offsets[i + 1]; ++k)  // i is `first`: receives the opposite
          if (touching[k]) add_stored(lanes, true, R, stored, stored_dashpot, touching, k, p.velocity, l.second[k]);
        for (int r = l.reverse_offsets[i]; r < l.reverse_offsets[i + 1]; ++r) {  // i is `second`
          const int k = l.reverse_pairs[r];
          if (touching[k]) add_stored(lanes, false, R, stored, stored_dashpot, touching, k, p.velocity, l.first[k]);
        }
#if TMS_TWO_LANES
        sum = Physics::unpack(lanes);
#endif
        Physics::add_walls(c, p, i, sum);
        const typename Physics::ParticleNext nx = Physics::finish_particle(c, p, i, sum);
        p.position[i] = nx.x;
        p.angular_velocity[i] = nx.w;
        if constexpr (implicit) v_next[i] = nx.v;
        else p.velocity[i] = nx.v;
        if constexpr (Physics::updates_temperature_in_pass) {
          p.temperature[i] = nx.T;
          p.conductivity[i] = nx.kappa;
        }
      }, Launch{});
      if constexpr (implicit) particles.velocity.swap(velocity_next_);
    }

   private:
    vec<StoredAction> pair_action_;        // each acting pair's action of this step
    vec<PairDashpot> pair_dashpot_;        // ... and its implicit dashpot, for damped pairs
    vec<typename Storage::template stored_type<field::Velocity>> velocity_next_;
    LoopBalance pair_balance_, particle_balance_;  // the host threads' split of each pass
  };
};
using GatherSchedule = BasicGatherSchedule<>;

}  // namespace tms
