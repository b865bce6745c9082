// fire_report.hpp: what tms-fire tells the user: the line at the start (counts, factors, steps,
// backend, memory), the progress line every 2 s, where the wall time went, the summary at the end,
// and the plots (scripts/plot_fire.py, when python3 with matplotlib is there).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "fire_plan.hpp"
#include "fire_tables.hpp"

namespace fire {

namespace detail {

inline std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[32];
  if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

// Where scripts/plot_fire.py is: beside the source tree of this binary (build/bin/../../scripts) or
// installed (bin/../share/tms/scripts).
inline std::filesystem::path find_plot_script() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::vector<std::filesystem::path> candidates;
  if (!ec) {
    candidates.push_back(exe.parent_path() / "../../scripts/plot_fire.py");
    candidates.push_back(exe.parent_path() / "../share/tms/scripts/plot_fire.py");
  }
  candidates.push_back("scripts/plot_fire.py");
  for (const auto& c : candidates)
    if (std::filesystem::exists(c, ec)) return std::filesystem::weakly_canonical(c, ec);
  return {};
}

inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace detail

// "tms-fire: 3002 particles, 1351 outer, S_a = ..., 30000 steps of 0.01 s on openmp (2 threads), ... MB".
template <class B>
std::string start_line(const B& backend, const Plan& p, double memory_bytes, std::size_t particles) {
  std::string s = "tms-fire: " + std::to_string(p.particles) + " particles, " + std::to_string(p.outer) + " outer, S_a = " +
                  detail::g(p.scaling.area) + ", S_l = " + detail::g(p.scaling.length) + ", " + std::to_string(p.total_steps) +
                  " steps of " + detail::fixed("%g", p.dt) + " s on " + B::name;
  if constexpr (requires { backend.thread_count(); }) {
    const int n = backend.thread_count();
    s += " (" + std::to_string(n) + (n == 1 ? " thread)" : " threads)");
  }
  char mem[96];
  std::snprintf(mem, sizeof mem, ", %.4g MB on the backend (%.0f B per particle)\n", memory_bytes / 1e6,
                memory_bytes / static_cast<double>(particles));
  return s + mem;
}

inline std::string progress_line(double t, double end, double furnace, double steps_per_s, double eta_s, const Observation& last,
                                 std::size_t heat_substeps) {
  char line[256];
  std::snprintf(line, sizeof line,
                "t = %.1f / %.1f s  furnace %.0f K  %.0f steps/s  ETA %s  mean T %.0f K  density %.4f  heat sub-steps %zu\n", t,
                end, furnace, steps_per_s, detail::duration_text(eta_s).c_str(), last.mean, last.density_bulk, heat_substeps);
  return line;
}

// What the heat sub-steps did (tms::HeatSubsteps): how many per step, and their share of the stepping
// time (on the sampled steps, tms::StepProfile).
inline std::string heat_line(const tms::HeatSubstepStats& h, const tms::StepProfile& p) {
  char t[256];
  std::snprintf(t, sizeof t,
                "tms-fire: heat: %.3g explicit sub-steps per step on average (at most %zu, %zu in the last step; limit %.4g s "
                "there), %.1f %% of the stepping time (%zu sampled steps)\n",
                h.mean(), h.most, h.last, h.last_limit, 100.0 * p.heat_share(), p.samples);
  return t;
}

// Where the wall time went.
struct WallTime {
  double wall = 0, outputs = 0, observe = 0, checkpoint = 0, wait = 0;  // [s]; outputs = observe + checkpoint + writing + wait
  std::string line(double steps, double particles) const {
    char t[384];
    const double stepping = wall - outputs;
    std::snprintf(t, sizeof t,
                  "tms-fire: wall %.1f s: stepping %.1f s (%.3g ms per step, %.3g particle-steps/s), outputs %.1f s "
                  "(observables and snapshot data %.1f s, checkpoint downloads %.1f s, waiting for the writer %.1f s)\n",
                  wall, stepping, steps > 0 ? 1e3 * stepping / steps : 0.0, wall > outputs ? steps * particles / stepping : 0.0,
                  outputs, observe, checkpoint, wait);
    return t;
  }
};

inline std::string summary_line(std::size_t particles, double t, double wall, double steps, const Observation& f) {
  char s[512];
  std::snprintf(s, sizeof s,
                "tms-fire: done, %zu particles, t = %.1f s in %.1f s wall (%.0f steps/s). Final: centre %.1f K, relative "
                "density %.4f (bulk) %.4f (local) %.4f (neck), coordination %.2f, r_c/R %.3f, radial shrinkage %.2f %%, "
                "axial %.2f %%\n",
                particles, t, wall, wall > 0 ? steps / wall : 0.0, f.centre, f.density_bulk, f.density_local, f.density_neck,
                f.coordination, f.neck_ratio, 100 * f.radial, 100 * f.axial);
  return s;
}

// Runs scripts/plot_fire.py on the folder with the first Python that has matplotlib (a pyenv python3
// may lack the Debian package's module); says how to make the plots later if it cannot.
inline void make_plots(const std::filesystem::path& dir, bool quiet, std::ostream& err) {
  const auto script = detail::find_plot_script();
  std::string python;
  for (const char* py : {"python3", "/usr/bin/python3"})
    if (std::system((std::string(py) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0) {
      python = py;
      break;
    }
  if (!script.empty() && !python.empty()) {
    const std::string cmd = python + " " + detail::shell_quote(script.string()) + " " + detail::shell_quote(dir.string()) +
                            (quiet ? " >/dev/null 2>&1" : " 1>&2");
    if (std::system(cmd.c_str()) != 0) err << "tms-fire: the plots failed; make them later with: " << cmd << "\n";
  } else {
    err << "tms-fire: no plots (" << (python.empty() ? "python3 with matplotlib not found" : "scripts/plot_fire.py not found")
        << "); make them later with: python3 scripts/plot_fire.py " << dir.string() << "\n";
  }
}

}  // namespace fire
