// tms/thermal/furnace.hpp: the furnace temperature program T_env(t) (MODEL.md 7), which the surface
// mechanisms (radiation, convection) read through Simulation::set_environment_temperature. Host only.
//
// A program is a piecewise-linear T_env(t) built from segments that start at t = 0 with the initial
// temperature (default T_0 = 298.15 K):
//   jump_to(T)            instantaneous change (T_env = T from that time on; right-continuous)
//   heat_to(T, rate)      constant heating rate [K/s] up to T
//   hold(duration)        constant temperature for duration [s]
//   cool_to(T, rate)      constant cooling rate [K/s] down to T
// After the last segment T_env stays at the last temperature; before t = 0 it is the initial one.
// The paper's cases: instantaneous(T_hold) and constant_rate(rate, T_hold) give
// T_env(t) = min(T_0 + rate t, T_hold).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace tms {

class FurnaceProgram {
 public:
  // One corner of the piecewise-linear program. Two points at the same time are a jump.
  struct Point {
    double time;         // [s]
    double temperature;  // [K]
  };

  explicit FurnaceProgram(double initial_temperature = 298.15) {
    check_temperature("initial_temperature", initial_temperature);
    points_.push_back({0.0, initial_temperature});
  }

  // The paper's instantaneous firing: T_env = T_hold from t = 0 (for hold_time, then stays).
  static FurnaceProgram instantaneous(double hold_temperature, double hold_time = 0.0,
                                      double initial_temperature = 298.15) {
    FurnaceProgram p(initial_temperature);
    p.jump_to(hold_temperature);
    if (hold_time > 0) p.hold(hold_time);
    return p;
  }
  // Constant heating rate [K/s] from the initial temperature to T_hold, then hold.
  static FurnaceProgram constant_rate(double rate, double hold_temperature, double hold_time = 0.0,
                                      double initial_temperature = 298.15) {
    FurnaceProgram p(initial_temperature);
    p.heat_to(hold_temperature, rate);
    if (hold_time > 0) p.hold(hold_time);
    return p;
  }

  FurnaceProgram& jump_to(double temperature) {
    check_temperature("jump_to: temperature", temperature);
    points_.push_back({end_time(), temperature});
    return *this;
  }
  FurnaceProgram& heat_to(double temperature, double rate) {
    check_temperature("heat_to: temperature", temperature);
    check_rate("heat_to: rate", rate);
    if (!(temperature > final_temperature()))
      fail("heat_to: temperature", temperature, "above the program's temperature before it", final_temperature());
    return ramp(temperature, rate);
  }
  FurnaceProgram& cool_to(double temperature, double rate) {
    check_temperature("cool_to: temperature", temperature);
    check_rate("cool_to: rate", rate);
    if (!(temperature < final_temperature()))
      fail("cool_to: temperature", temperature, "below the program's temperature before it", final_temperature());
    return ramp(temperature, rate);
  }
  FurnaceProgram& hold(double duration) {
    if (!(duration >= 0) || !std::isfinite(duration))
      fail("hold: duration", duration, "finite and >= 0 s (after the last segment the temperature holds anyway)");
    points_.push_back({end_time() + duration, final_temperature()});
    return *this;
  }

  // T_env(t) [K].
  double temperature(double time) const {
    // the last point at or before t (upper_bound: a jump at t already counts at t)
    const auto after = std::upper_bound(points_.begin(), points_.end(), time,
                                        [](double t, const Point& p) { return t < p.time; });
    if (after == points_.begin()) return points_.front().temperature;
    if (after == points_.end()) return points_.back().temperature;
    const Point& a = *(after - 1);
    const Point& b = *after;  // b.time > time >= a.time, so b.time > a.time
    return a.temperature + (b.temperature - a.temperature) * (time - a.time) / (b.time - a.time);
  }

  double initial_temperature() const { return points_.front().temperature; }
  double final_temperature() const { return points_.back().temperature; }
  double end_time() const { return points_.back().time; }  // end of the last segment [s]
  const std::vector<Point>& points() const { return points_; }

 private:
  std::vector<Point> points_;

  FurnaceProgram& ramp(double temperature, double rate) {
    const double duration = std::abs(temperature - final_temperature()) / rate;
    points_.push_back({end_time() + duration, temperature});
    return *this;
  }
  [[noreturn]] static void fail(const char* name, double value, const char* allowed) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "FurnaceProgram::%s = %g is out of range; allowed: %s", name, value, allowed);
    throw std::invalid_argument(buf);
  }
  [[noreturn]] static void fail(const char* name, double value, const char* allowed, double reference) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "FurnaceProgram::%s = %g K is out of range; allowed: %s, %g K", name, value,
                  allowed, reference);
    throw std::invalid_argument(buf);
  }
  static void check_temperature(const char* name, double t) {
    if (!(t > 0) || !std::isfinite(t)) fail(name, t, "finite and > 0 K (kelvin, not °C)");
  }
  static void check_rate(const char* name, double r) {
    if (!(r > 0) || !std::isfinite(r)) fail(name, r, "finite and > 0 K/s (250 °C/s = 250 K/s)");
  }
};

}  // namespace tms
