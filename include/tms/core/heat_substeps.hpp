// tms/core/heat_substeps.hpp: heat on its own clock (tms::HeatSubsteps, tms/thermal/heat_integration.hpp).
// After the step's pass has moved the particles and stored every contact's conductance G_ij (at the
// step's start: the same positions and conductivities the explicit update would use), the temperatures
// take n explicit sub-steps of h = dt / n:
//
//   Q_i = sum_j G_ij (T_j - T_i) + the surface mechanisms' heat at T_i,   T_i += h Q_i / (m_i c_p(T_i))
//
// with n = ceil(dt / (safety x min_i C_i / sum_j G_ij)) (the surface's linearised conductance counted in
// the sum), so every sub-step is stable; isothermal walls (tms/walls/) enter like pairs whose partner's
// temperature is fixed: their conductances G_w, stored by the pass, add G_w (T_w - T_i) to Q_i after the
// pairs and count in the sum; after the last, kappa(T) is refreshed. The first sub-step is taken as one
// of the whole dt in the same pass that finds each particle's limit, into second buffers: where one
// sub-step is stable (most steps: tms-fire's default scenario takes one in every step) that pass is the
// whole heat step, and only where n > 1 are its results dropped and the n sub-steps taken. Each contact's exchange
// enters its two particles with opposite signs (the same products, negated), so conduction conserves heat
// to rounding; the pairs are summed in the fixed order of the explicit update, which n = 1 reproduces bit
// for bit. The pair mechanisms must be linear in T_j - T_i at fixed conductance (conduction is).
#pragma once

#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>

#include "tms/concepts.hpp"
#include "tms/core/guard.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/neighbor/verlet_list.hpp"

namespace tms {

// What the sub-steps have done so far.
struct HeatSubstepStats {
  std::size_t last = 0;      // sub-steps of the last step
  std::size_t most = 0;      // the most in one step
  std::size_t steps = 0;     // steps taken
  std::size_t substeps = 0;  // sub-steps in all
  double last_limit = 0;     // the stability limit of the last step [s]
  double mean() const { return steps ? static_cast<double>(substeps) / static_cast<double>(steps) : 0.0; }
};

template <class Physics, class B, class Storage>
class HeatSubstepper {
 public:
  using Heat = typename Physics::heat_type;
  using Integration = typename Physics::heat_integration_type;
  using Arrays = ParticleArrays<B, Storage>;
  using Constants = typename Physics::Constants;
  template <class T>
  using vec = typename B::template vector<T>;

  void resize(std::size_t particles) {
    temperature_next_.resize(particles);
    conductivity_next_.resize(particles);
    particle_limit_.resize(particles);
  }
  std::size_t memory_bytes() const { return allocated_bytes(temperature_next_, conductivity_next_, particle_limit_); }
  const HeatSubstepStats& stats() const { return stats_; }
  // Continues the counts of an earlier run (tms/distributed/ rebuilds a rank's Simulation at migrations).
  void restore_stats(const HeatSubstepStats& s) { stats_ = s; }

  // The stable heat step over the stored conductances [s] (infinite where nothing exchanges heat).
  double limit(const B& backend, const Arrays& particles, const PairListView& l, const double* G, const Constants& c) const {
    const auto p = particles.view();
    return reduce_min(backend, p.size, TMS_LAMBDA(std::size_t ii) {
      const int i = static_cast<int>(ii);
      return own_limit(Physics::heat_capacity(c, p, i), conductance_sum(c, p, l, G, i));
    });
  }

  // One step's heat: the sub-step count, then the sub-steps. Throws InstabilityError where the limit is
  // not positive, or where the step needs more than the policy's largest count of sub-steps. Where the
  // last step took one sub-step, this one is first taken whole in the pass that finds the limit (kept
  // where one is enough); otherwise the limit comes from its own lighter pass. Either way the same bits.
  // hooks (tms/core/step_hooks.hpp): the limit over the whole system, and what runs between sub-steps.
  template <class Hooks>
  std::size_t run(const B& backend, Arrays& particles, const PairListView& l, const double* G, const Constants& c,
                  std::size_t step, double time, Hooks&& hooks) {
    const bool tried_whole = stats_.last <= 1;
    const double stable = hooks.heat_limit(tried_whole ? whole_step_and_limit(backend, particles, l, G, c)
                                                       : limit(backend, particles, l, G, c));
    stats_.last_limit = stable;
    if (!(stable > 0)) {
      std::ostringstream s;
      s << "tms::Simulation: the heat equation has no positive stable time step at step " << step << " (t = " << time
        << " s; min_i C_i / sum_j G_ij = " << stable << " s): some particle's heat capacity or conductance is not "
        << "positive. Likely cause: a temperature outside the range where the material's correlations hold (c_p of "
        << "the alumina correlation turns negative below about 110 K), or an invalid material property.";
      throw InstabilityError(s.str());
    }
    const double dt = c.dt, allowed = Integration::safety * stable;
    const double wanted = std::isfinite(stable) ? std::ceil(dt / allowed) : 1.0;
    if (!(wanted <= static_cast<double>(Integration::max_substeps))) {
      std::ostringstream s;
      s << "tms::Simulation: the heat equation needs " << wanted << " sub-steps of the step dt = " << dt << " s at step "
        << step << " (t = " << time << " s; its stability limit min_i C_i / sum_j G_ij is " << stable << " s), more than "
        << "the " << Integration::max_substeps << " allowed (tms::HeatSubsteps<" << Integration::max_substeps << ">). Use a "
        << "time step below " << Integration::max_substeps * allowed << " s, or a smaller conduction scaling S_l (or "
        << "smaller surface terms, S_a, where radiation binds); a mis-set S_l makes the conductances far too large.";
      throw HeatStepError(s.str(), step, time, dt, stable);
    }
    const std::size_t n = wanted < 1.0 ? 1 : static_cast<std::size_t>(wanted);
    if (n == 1 && tried_whole) {  // the whole step is taken (the same bits as substep(dt, true, true, 1))
      particles.temperature.swap(temperature_next_);
      particles.conductivity.swap(conductivity_next_);
    } else {  // a whole step tried is dropped (heat_flow and the walls' heat are rewritten by the first sub-step)
      const double h = dt / static_cast<double>(n);
      for (std::size_t s = 0; s < n; ++s) {
        substep(backend, particles, l, G, c, h, s == 0, s + 1 == n, static_cast<double>(n));
        if (s + 1 < n) hooks.between_heat_substeps(particles);
      }
    }
    stats_.last = n;
    stats_.most = n > stats_.most ? n : stats_.most;
    ++stats_.steps;
    stats_.substeps += n;
    return n;
  }

  // One explicit step of the whole dt into the second buffers (temperature, kappa; heat_flow and the walls'
  // heat directly, as one sub-step's first and last), with each particle's own limit; returns their minimum.
  double whole_step_and_limit(const B& backend, Arrays& particles, const PairListView& l, const double* G,
                              const Constants& c) {
    const typename Arrays::view_type p = particles.view();
    auto* T_next = raw(temperature_next_);
    auto* kappa_next = raw(conductivity_next_);
    double* limits = raw(particle_limit_);
    parallel_for(backend, p.size, TMS_LAMBDA(std::size_t ii) {
      const int i = static_cast<int>(ii);
      const double T = p.temperature[i];
      double G_sum;  // sum_j G_ij, found in the same walk over the contacts as Q_i
      const double q = heat_in</*WithConductance=*/true>(c, p, l, G, i, T, 1.0, true, G_sum);
      const double C = Physics::heat_capacity(c, p, i);
      limits[i] = own_limit(C, G_sum);
      const double T_new = T + c.dt * q / C;  // eq. 11
      T_next[i] = T_new;
      p.heat_flow[i] = q;
      kappa_next[i] = Heat::conductivity(c.heat, Physics::material_of(p, i), T_new);
    });
    return reduce_min(backend, p.size, TMS_LAMBDA(std::size_t i) { return limits[i]; });
  }

  // One sub-step of h from the temperatures in `particles` into the second buffer, swapped in. `first`:
  // heat_flow starts from this sub-step's Q / n (the step's mean heat flow after the last); `last`: kappa
  // is refreshed from the new temperatures.
  void substep(const B& backend, Arrays& particles, const PairListView& l, const double* G, const Constants& c, double h,
               bool first, bool last, double n) {
    const typename Arrays::view_type p = particles.view();
    auto* T_next = raw(temperature_next_);
    parallel_for(backend, p.size, TMS_LAMBDA(std::size_t ii) {
      const int i = static_cast<int>(ii);
      const double T = p.temperature[i];
      double unused;
      const double q = heat_in</*WithConductance=*/false>(c, p, l, G, i, T, n, first, unused);
      const double T_new = T + h * q / Physics::heat_capacity(c, p, i);  // eq. 11
      T_next[i] = T_new;
      const double mean_part = q / n;
      p.heat_flow[i] = first ? mean_part : static_cast<double>(p.heat_flow[i]) + mean_part;
      if (last) p.conductivity[i] = Heat::conductivity(c.heat, Physics::material_of(p, i), T_new);
    });
    particles.temperature.swap(temperature_next_);
  }

 private:
  static TMS_HD TMS_INLINE double own_limit(double C, double sum) { return sum > 0 ? C / sum : HUGE_VAL; }

  // sum_j G_ij over the stored conductances, with the surface's linearised conductance and the walls'.
  template <class View>
  static TMS_HD TMS_INLINE double conductance_sum(const Constants& c, const View& p, const PairListView& l,
                                                  const double* G, int i) {
    double sum = Physics::environment_conductance(c, p, i) + Physics::stored_wall_conductance(c, i);
    if constexpr (Heat::has_pair_mechanisms) {
      for (int k = l.offsets[i]; k < l.offsets[i + 1]; ++k) sum += G[k];
      for (int k = l.reverse_offsets[i]; k < l.reverse_offsets[i + 1]; ++k) sum += G[l.reverse_pairs[k]];
    } else {
      (void)l, (void)G;
    }
    return sum;
  }

  // Q_i at the particle's temperature T: the pairs in the explicit update's order (i is `first`, heat in;
  // then `second`, the pair's heat out of first), the isothermal walls (n, first: their share of the
  // step's mean heat flow), the surface mechanisms. WithConductance: G_sum gets conductance_sum's value
  // (the same sum in the same order) from the same walk over the contacts; otherwise it is not written.
  template <bool WithConductance, class View>
  static TMS_HD TMS_INLINE double heat_in(const Constants& c, const View& p, const PairListView& l, const double* G, int i,
                                          double T, double n, bool first, double& G_sum) {
    double q = 0.0, g = 0.0;
    if constexpr (WithConductance) g = Physics::environment_conductance(c, p, i) + Physics::stored_wall_conductance(c, i);
    if constexpr (Heat::has_pair_mechanisms) {
      for (int k = l.offsets[i]; k < l.offsets[i + 1]; ++k) {
        const double G_k = G[k];
        q += G_k * (p.temperature[l.second[k]] - T);
        if constexpr (WithConductance) g += G_k;
      }
      for (int r = l.reverse_offsets[i]; r < l.reverse_offsets[i + 1]; ++r) {
        const int k = l.reverse_pairs[r];
        const double G_k = G[k];
        q -= G_k * (T - p.temperature[l.first[k]]);
        if constexpr (WithConductance) g += G_k;
      }
    } else {
      (void)l, (void)G;
    }
    if constexpr (WithConductance) G_sum = g;
    else (void)G_sum, (void)g;
    Physics::add_wall_substep_heat(c, i, T, n, first, q);  // isothermal walls (nothing without)
    if constexpr (Heat::has_particle_mechanisms)
      q += Heat::particle_heat(c.heat, SurfaceContext{p.radius[i], T, c.environment_temperature, p.flags[i]});
    return q;
  }

  vec<typename Storage::template stored_type<field::Temperature>> temperature_next_;
  vec<typename Storage::template stored_type<field::Conductivity>> conductivity_next_;
  vec<double> particle_limit_;
  HeatSubstepStats stats_;
};

}  // namespace tms
