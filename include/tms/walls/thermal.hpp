// tms/walls/thermal.hpp: a wall's thermal condition. An adiabatic wall exchanges no heat (its contacts
// see it at the particle's own temperature, so a sintering law's contact temperature is the
// particle's); an isothermal wall is held at a temperature T_w and conducts through each contact by
// the heat model's pair mechanisms, as a particle of conductivity kappa_w at T_w would (for
// tms::Conduction: Q = 2 r_c S_l f_res kappa_iw (T_w - T_i), kappa_iw the harmonic-type mean of
// kappa(T_i) and kappa_w, r_c = sqrt(4 R_i delta): docs/walls.md).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace tms {

struct WallThermal {
  enum class Condition : unsigned char { adiabatic, isothermal };
  Condition condition = Condition::adiabatic;
  double temperature = 0;   // T_w [K] (isothermal)
  double conductivity = 0;  // kappa_w [W/(m K)] (isothermal), the wall material's at T_w

  static WallThermal adiabatic() { return {}; }
  static WallThermal isothermal(double temperature, double conductivity) {
    return {Condition::isothermal, temperature, conductivity};
  }
  bool is_isothermal() const { return condition == Condition::isothermal; }
};

namespace detail {
inline void check_thermal(const WallThermal& t, const std::string& who) {
  if (!t.is_isothermal()) return;
  if (!(t.temperature > 0) || !std::isfinite(t.temperature))
    throw std::invalid_argument(who + ": thermal.temperature = " + std::to_string(t.temperature) +
                                " is out of range; allowed: finite and > 0 K");
  if (!(t.conductivity >= 0) || !std::isfinite(t.conductivity))
    throw std::invalid_argument(who + ": thermal.conductivity = " + std::to_string(t.conductivity) +
                                " is out of range; allowed: finite and >= 0 W/(m K)");
}
}  // namespace detail

}  // namespace tms
