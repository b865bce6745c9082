// tms/contact/tms_law.hpp: the TMS contact law (MODEL.md 3), composed from three laws and a selector,
// each its own policy so one can be replaced without touching the others:
//
//   Elastic    a ContactLaw acting below T_min             (default HertzMindlin, 3.1)
//   Sintering  a stateless law: eval(p, g) -> ContactForce  (default ParhamiMcMeeking, 3.2)
//   Repulsion  a stateless law with onset_overlap(p, g)     (default HertzRepulsion, 3.3)
//   Selector   select(p, g, onset_overlap) -> Regime        (default TemperatureSelector, eq. 12)
//
// State changes (MODEL.md 3.2): while a contact sinters, its elastic state is relaxed to the current
// configuration every step, i.e. delta_pl := delta (tracking it) and the tangential spring is reset.
// "Relaxed" is the elastic law's `relax(p, g, state)` if it has one, else its stress-free start state
// `initial_state(p, g, true)` (for Hertz-Mindlin: delta_pl = delta, spring 0). If the contact cools
// again the elastic law resumes about that sintered state. Beyond delta_max the sintering force keeps
// acting and the repulsion is added on top (MODEL.md 3.3: no on/off limit cycle at delta_max).
//
// Example, JKR below T_min and the stock sintering: TmsContact<MyJkr>; another sintering law:
// TmsContact<HertzMindlin, MySintering>.
#pragma once

#include <concepts>

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"
#include "tms/contact/hertz_mindlin.hpp"
#include "tms/contact/regime.hpp"
#include "tms/contact/repulsion.hpp"
#include "tms/contact/sintering.hpp"

namespace tms {

// A stateless force law (sintering, repulsion): Params and eval(p, g) -> ContactForce.
template <class L>
concept StatelessContactLaw = requires { typename L::Params; } &&
    requires(const typename L::Params& p, const ContactGeometry& g) {
      { L::eval(p, g) } -> std::same_as<ContactForce>;
    };

// A repulsion law also says from which overlap it acts (delta_max).
template <class L>
concept RepulsionLaw = StatelessContactLaw<L> && requires(const typename L::Params& p, const ContactGeometry& g) {
  { L::onset_overlap(p, g) } -> std::convertible_to<double>;
};

template <class S>
concept RegimeSelector = requires { typename S::Params; } &&
    requires(const typename S::Params& p, const ContactGeometry& g, double onset) {
      { S::select(p, g, onset) } -> std::same_as<Regime>;
    };

namespace detail {
TMS_HD TMS_INLINE void accumulate(ContactForce& a, const ContactForce& b) {
  a.force += b.force;
  a.tangential += b.tangential;
  a.normal_damping += b.normal_damping;
  a.tangential_damping += b.tangential_damping;
}
}  // namespace detail

template <class Elastic = HertzMindlin, class Sintering = ParhamiMcMeeking, class Repulsion = HertzRepulsion,
          class Selector = TemperatureSelector>
struct TmsContact {
  static_assert(ContactLaw<Elastic>, "TmsContact: the elastic policy must be a tms::ContactLaw (Params, State, eval, initial_state)");
  static_assert(StatelessContactLaw<Sintering>, "TmsContact: the sintering policy must provide Params and eval(params, geometry) -> ContactForce");
  static_assert(RepulsionLaw<Repulsion>, "TmsContact: the repulsion policy must provide Params, eval(params, geometry) and onset_overlap(params, geometry)");
  static_assert(RegimeSelector<Selector>, "TmsContact: the selector must provide Params and select(params, geometry, onset_overlap) -> Regime");

  using elastic_law = Elastic;
  using sintering_law = Sintering;
  using repulsion_law = Repulsion;
  using selector = Selector;

  struct Params {
    typename Elastic::Params elastic{};
    typename Sintering::Params sintering{};
    typename Repulsion::Params repulsion{};
    typename Selector::Params selector{};
  };

  struct State {
    typename Elastic::State elastic{};
    Regime regime = Regime::none;  // this step's regime (none: not touching); for observers
  };

  // The sintering viscosity comes back as implicit damping (tms/core/integrator.hpp).
  static constexpr bool implicit_damping = true;

  // Default policies from material values (MODEL.md 3.1 defaults: Al2O3).
  static Params make(double youngs_modulus = 3.8e11, double poisson_ratio = 0.23, double restitution = 0.1,
                     double friction = 0.5, double minimum_temperature = 1373.15, double max_neck_ratio = 0.8)
    requires(std::same_as<Elastic, HertzMindlin> && std::same_as<Repulsion, HertzRepulsion> &&
             std::same_as<Selector, TemperatureSelector>)
  {
    Params p;
    p.elastic = HertzMindlin::make(youngs_modulus, poisson_ratio, restitution, friction);
    p.repulsion = HertzRepulsion::make(p.elastic, max_neck_ratio);
    p.selector.minimum_temperature = minimum_temperature;
    return p;
  }

  static TMS_HD TMS_INLINE State initial_state(const Params& p, const ContactGeometry& g, bool at_start) {
    State s;
    s.elastic = Elastic::initial_state(p.elastic, g, at_start);
    return s;
  }

  // Stress-free elastic state at the current configuration (MODEL.md 3.2).
  static TMS_HD TMS_INLINE void relax(const Params& p, const ContactGeometry& g, typename Elastic::State& s) {
    if constexpr (requires { Elastic::relax(p.elastic, g, s); }) Elastic::relax(p.elastic, g, s);
    else s = Elastic::initial_state(p.elastic, g, true);
  }

  // What eval returns: the elastic law's type (ContactForceCouple if the elastic law has a couple).
  using force_type = contact_force_t<Elastic>;

  static TMS_HD TMS_INLINE force_type eval(const Params& p, const ContactGeometry& g, State& s) {
    const double onset = Repulsion::onset_overlap(p.repulsion, g);
    const Regime regime = Selector::select(p.selector, g, onset);
    const bool touching = g.overlap > 0.0;
    s.regime = touching ? regime : Regime::none;
    if (regime == Regime::elastic) return Elastic::eval(p.elastic, g, s.elastic);
    if (!touching || regime == Regime::none) return force_type{};  // hot and apart: nothing acts
    relax(p, g, s.elastic);                                         // delta_pl := delta, spring reset
    force_type f{};
    static_cast<ContactForce&>(f) = Sintering::eval(p.sintering, g);
    if (regime == Regime::sintering_repulsion) detail::accumulate(f, Repulsion::eval(p.repulsion, g));
    return f;
  }
};

static_assert(ContactLaw<TmsContact<>>, "TmsContact must satisfy tms::ContactLaw");
static_assert(has_implicit_damping<TmsContact<>>(), "TmsContact returns implicit sintering damping");

// Host-side check of the default composition's parameters (throws std::invalid_argument).
inline void validate(const TmsContact<>::Params& p) {
  validate(p.elastic);
  validate(p.sintering);
  validate(p.repulsion);
  validate(p.selector);
}

}  // namespace tms
