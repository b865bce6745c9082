// tms/contact/no_force.hpp: a contact law that exerts nothing, for heat-only studies over a static
// packing (with the tms::Frozen integrator) and for tests of other parts.
#pragma once

#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"

namespace tms {

// A law that exerts nothing (heat-only studies over a static packing).
struct NoForce {
  struct Params {};
  struct State {};
  static TMS_HD TMS_INLINE State initial_state(const Params&, const ContactGeometry&, bool) { return {}; }
  static TMS_HD TMS_INLINE ContactForce eval(const Params&, const ContactGeometry&, State&) { return {}; }
};

}  // namespace tms
