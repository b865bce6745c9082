// tms/contact/regime.hpp: which law acts on a contact (MODEL.md 3, paper eq. 12), decided per contact
// and per step from the contact temperature and the overlap:
//
//   T_bar <  T_min                         elastic (Hertz-Mindlin about the plastic overlap, 3.1)
//   T_bar >= T_min and delta <  delta_max  sintering (3.2)
//   T_bar >= T_min and delta >= delta_max  sintering plus repulsion (3.3)
//
// The regime is stored in the contact state (TmsContact::State::regime) so observers can count the
// contacts in each regime (count_regimes below).
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"

namespace tms {

enum class Regime : unsigned char {
  none = 0,                 // not touching (delta <= 0) or not evaluated yet
  elastic = 1,              // below T_min: the elastic law (Hertz-Mindlin by default)
  sintering = 2,            // at or above T_min, below delta_max
  sintering_repulsion = 3,  // at or above T_min, at or beyond delta_max
};

// Eq. 12 with the temperature threshold T_min; delta_max comes from the repulsion law. A cold pair is
// elastic at any overlap (the elastic law decides whether it touches: an adhesive law may act at
// delta < 0); a hot pair sinters, with repulsion from delta_max on.
struct TemperatureSelector {
  struct Params {
    // T_min [K]: the paper's table (1100 C); its text says 1050 C (1323.15 K).
    double minimum_temperature = 1373.15;
  };

  static TMS_HD TMS_INLINE Regime select(const Params& p, const ContactGeometry& g, double max_overlap) {
    if (g.mean_temperature() < p.minimum_temperature) return Regime::elastic;
    return g.overlap < max_overlap ? Regime::sintering : Regime::sintering_repulsion;
  }
};

inline void validate(const TemperatureSelector::Params& p) {
  if (!(p.minimum_temperature > 0) || !std::isfinite(p.minimum_temperature))
    throw std::invalid_argument("tms::TemperatureSelector::Params::minimum_temperature = " +
                                std::to_string(p.minimum_temperature) + " is out of range; allowed: finite and > 0 K");
}

// Number of touching contacts in each regime (host). `records` is any range of contact records with a
// `state.regime` member, e.g. Simulation::contacts(); records with `active == false` (listed
// neighbours that do not touch; their state is stale) and regime none are skipped.
struct RegimeCounts {
  std::size_t elastic = 0, sintering = 0, sintering_repulsion = 0;
  std::size_t touching() const { return elastic + sintering + sintering_repulsion; }
};

template <class Records>
RegimeCounts count_regimes(const Records& records) {
  RegimeCounts c;
  for (const auto& r : records) {
    if constexpr (requires { bool(r.active); })
      if (!r.active) continue;
    switch (r.state.regime) {
      case Regime::elastic: ++c.elastic; break;
      case Regime::sintering: ++c.sintering; break;
      case Regime::sintering_repulsion: ++c.sintering_repulsion; break;
      default: break;
    }
  }
  return c;
}

}  // namespace tms
