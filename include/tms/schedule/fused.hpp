// tms/schedule/fused.hpp: the fused schedule. One pass over particles: each particle evaluates every
// pair it belongs to, integrates and writes its new state to a second buffer. A pair is evaluated by
// both its particles, with the same inputs in the same order through the same code, so the two forces
// are exactly opposite; the pair's own particle (`first`) writes the new contact state. Twice the pair
// arithmetic, nothing stored per pair but the contact state: the default of bandwidth-bound backends
// (CUDA).
// Launch: the LaunchShape of the pass (tms/core/execution.hpp). The pass is register-heavy and waits
// on the neighbours' scattered loads: on CUDA, capping its registers buys resident warps, and several
// lanes per particle (lanes_per_item: the lanes evaluate that many consecutive pairs at once, then
// each lane adds all of their actions in list order) buy parallelism. The sums keep the list order
// whatever the lanes, as the gather schedule's do. benchmarks/RESULTS.md has the measurements behind
// tms::Cuda's choice.
#pragma once

#include <cstddef>

#include "tms/concepts.hpp"
#include "tms/core/contact_store.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/neighbor/verlet_list.hpp"
#include "tms/schedule/schedule.hpp"

namespace tms {

template <class Launch = LaunchShape<>>
struct BasicFusedSchedule {
  static constexpr bool fused = true;
  static constexpr const char* name = "fused";
  using launch = Launch;

  template <class Physics, class B, class Storage>
  class engine {
   public:
    using Arrays = ParticleArrays<B, Storage>;
    using Contacts = ContactStore<B, Physics>;
    using state_type = typename Physics::state_type;
    using Constants = typename Physics::Constants;
    static constexpr bool heat = Physics::updates_temperature_in_pass;  // else temperatures are the sub-steps'
    static constexpr bool conductance = Physics::stores_conductance;
    template <class T>
    using vec = typename B::template vector<T>;
    template <class F>
    using vec_of = typename Arrays::template vector_of<F>;

    // The second buffers: the new particle state (n never changes) and the new contact states.
    void resize(std::size_t particles, std::size_t pairs) {
      state_next_.resize(pairs);
      flag_next_.resize(pairs);
      position_next_.resize(particles);
      velocity_next_.resize(particles);
      spin_next_.resize(particles);
      if constexpr (heat) {
        temperature_next_.resize(particles);
        conductivity_next_.resize(particles);
      }
    }
    std::size_t memory_bytes() const {
      return allocated_bytes(position_next_, velocity_next_, spin_next_, temperature_next_, conductivity_next_, state_next_,
                             flag_next_);
    }

    void step(const B& backend, Arrays& particles, Contacts& contacts, const PairListView& list, const Constants& c) {
      pass(backend, particles, contacts, list, c);
    }

    // Particle i walks its row (i is `first`, and the owner that writes the pair's new state) and then
    // its transposed row (i is `second`), evaluating each pair from the old state; the new particle
    // state goes to second buffers, swapped in afterwards, because the neighbours read the old one.
    void pass(const B& backend, Arrays& particles, Contacts& contacts, const PairListView& l, const Constants& c) {
      const std::size_t n = particles.size();
      const typename Arrays::view_type p = particles.view();
      const state_type* st = raw(contacts.state);
      const unsigned char* act = raw(contacts.flag);
      state_type* st_next = raw(state_next_);
      unsigned char* act_next = raw(flag_next_);
      auto* x_next = raw(position_next_);
      auto* v_next = raw(velocity_next_);
      auto* w_next = raw(spin_next_);
      auto* T_next = heat ? raw(temperature_next_) : nullptr;
      auto* kappa_next = heat ? raw(conductivity_next_) : nullptr;
      double* G = conductance ? raw(contacts.conductance) : nullptr;
      using Lanes = lanes_t<B, Launch>;
      parallel_for_lanes(backend, n, TMS_LAMBDA(std::size_t ii, Lanes lanes) {
        (void)T_next;  // nvcc: capture before use inside if constexpr
        (void)kappa_next;
        (void)G;
        const int i = static_cast<int>(ii);
        const double R = p.radius[i];
        typename Physics::ParticleSums sum = Physics::start_sums(c, p, i);
        const int row = l.offsets[i], own = l.offsets[i + 1] - row;
        const int rrow = l.reverse_offsets[i], total = own + (l.reverse_offsets[i + 1] - rrow);
        // One loop and one copy of the pair code for both rows, so both sides of a pair are evaluated
        // by identical instructions (exactly opposite forces). With several lanes per particle, the
        // lanes evaluate `lanes` consecutive pairs at a time and then every lane adds their actions in
        // list order: the same sums, in the same order, as with one lane (so results do not depend on
        // how many listed pairs do not touch, i.e. on when the list was built).
        for (int base = 0; base < total; base += static_cast<int>(lanes.size)) {
          const int t = base + static_cast<int>(lanes.rank());
          typename Physics::PairAction a;
          bool acts = false, is_first = false;
          int other = 0;
          if (t < total) {
            is_first = t < own;
            const int k = is_first ? row + t : l.reverse_pairs[rrow + t - own];
            const int a_i = l.first[k], a_j = l.second[k];
            state_type s = st[k];
            const unsigned char f = Physics::evaluate_pair(c, p, a_i, a_j, Physics::is_live(act[k]), s, a);
            acts = f != 0;
            if (is_first) {
              st_next[k] = s;
              act_next[k] = f == Physics::live_flag ? Physics::live_flag : static_cast<unsigned char>(0);
              if constexpr (conductance) G[k] = acts ? a.heat : 0.0;  // the sub-steps' G_ij
            }
            other = is_first ? a_j : a_i;
          }
          if constexpr (Lanes::size == 1) {
            if (acts) Physics::add_pair(sum, is_first, R, a, p.velocity, other);
          } else {
            for (unsigned r = 0; r < Lanes::size; ++r)
              if (lanes.broadcast(acts, r))
                Physics::add_pair(sum, lanes.broadcast(is_first, r), R, Physics::broadcast_action(lanes, a, r), p.velocity,
                                  lanes.broadcast(other, r));
          }
        }
        if (lanes.rank() != 0) return;
        Physics::add_walls(c, p, i, sum);
        const typename Physics::ParticleNext nx = Physics::finish_particle(c, p, i, sum);
        x_next[i] = nx.x;
        v_next[i] = nx.v;
        w_next[i] = nx.w;
        if constexpr (heat) {
          T_next[i] = nx.T;
          kappa_next[i] = nx.kappa;
        }
      }, Launch{});
      particles.position.swap(position_next_);
      particles.velocity.swap(velocity_next_);
      particles.angular_velocity.swap(spin_next_);
      if constexpr (heat) {
        particles.temperature.swap(temperature_next_);
        particles.conductivity.swap(conductivity_next_);
      }
      contacts.state.swap(state_next_);
      contacts.flag.swap(flag_next_);
    }

   private:
    vec_of<field::Position> position_next_;
    vec_of<field::Velocity> velocity_next_;
    vec_of<field::AngularVelocity> spin_next_;
    vec_of<field::Temperature> temperature_next_;
    vec_of<field::Conductivity> conductivity_next_;
    vec<state_type> state_next_;
    vec<unsigned char> flag_next_;
  };
};
using FusedSchedule = BasicFusedSchedule<>;

}  // namespace tms
