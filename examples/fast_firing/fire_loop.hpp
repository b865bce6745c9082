// fire_loop.hpp: the firing itself, once the set-up has passed every check: step, and at the steps the
// plan fixes, observe and write (tables, snapshots, checkpoints, on the background writer); stop
// cleanly on a signal, at --max-wall-time or at the end. A value that is not finite, or an unstable
// step, stops the run with a message naming the quantity, the step and the likely cause: the tables
// up to the last valid row are written, and the last checkpoint, like every checkpoint, holds a finite
// state (check_state), so nothing non-finite is ever written.
//
// Determinism: every output happens at a step count fixed by the scenario, and the run's own state
// (RunState) travels in the checkpoint, so `--resume DIR` continues bit-identically.
#pragma once

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <ostream>
#include <stdexcept>
#include <string>

#include <tms/io/background_writer.hpp>
#include <tms/io/checkpoint.hpp>
#include <tms/io/particle_csv.hpp>
#include <tms/io/vtk.hpp>
#include <tms/io/wall_vtk.hpp>

#include "fire_folder.hpp"
#include "fire_options.hpp"
#include "fire_plan.hpp"
#include "fire_report.hpp"
#include "fire_signals.hpp"
#include "fire_state.hpp"
#include "fire_tables.hpp"

namespace fire {

// Which outputs a step writes.
struct Outputs {
  bool series = false, profile = false, vtu = false, csv = false;
  bool any() const { return series || profile || vtu || csv; }
};

template <class Sim, class Heat>
class FiringRun {
 public:
  using Clock = std::chrono::steady_clock;

  FiringRun(Sim& sim, const Options& opt, const tms::Scenario& sc, const Plan& plan, const typename Heat::Params& heat,
            RunState& state, const OutputFolder& folder, std::string signature, double last_checkpoint_time)
      : sim_(sim), opt_(opt), sc_(sc), plan_(plan), heat_(heat), st_(state), dir_(folder.path()), signature_(std::move(signature)),
        furnace_(make_furnace(sc)), last_checkpoint_time_(last_checkpoint_time) {}

  // Runs to the end (or a stop) and reports; returns the exit code.
  int run() {
    std::ostream& err = *opt_.err;
    StopSignals signals;
    const std::size_t first_step = sim_.step_count();
    WallTime w;
    const auto wall0 = Clock::now();
    int stopped_by = 0;  // the signal, or -1: the wall-time limit
    try {
      if (first_step == 0) {
        last_ = record(0, {true, plan_.profile_steps.count(0) > 0, true, plan_.csv_every > 0});
        flush();
        writer_.drain();  // a bad output folder fails here, before the first step
      } else {
        last_ = record(first_step, {});  // a resumed run: observed, nothing written
      }
      stopped_by = loop(first_step, wall0, w);
    } catch (const NonFiniteValue& e) {
      return stop_on_failure(e.what() + std::string(". Likely cause: ") + e.cause, true);
    } catch (const tms::HeatStepError& e) {  // the library's numbers, the advice in the scenario's keys
      return stop_on_failure(heat_step_message<Heat>(sim_, heat_, sc_, plan_.scaling, sim_.environment_temperature(), e.limit), false);
    } catch (const tms::InstabilityError& e) {  // names the step itself
      return stop_on_failure(e.what(), false);
    }
    const auto d0 = Clock::now();  // every queued file complete before the run reports anything
    writer_.drain();
    w.wait = std::chrono::duration<double>(Clock::now() - d0).count();
    w.outputs += w.wait;
    w.wall = std::chrono::duration<double>(Clock::now() - wall0).count();
    const double steps_run = static_cast<double>(sim_.step_count() - first_step);
    const std::string timing = w.line(steps_run, static_cast<double>(sim_.size())) + heat_line(sim_.heat_substeps(), sim_.profile());
    if (stopped_by != 0) {
      err << timing << "tms-fire: "
          << (stopped_by < 0 ? std::string("stopped at the wall-time limit") : std::string("interrupted by ") + StopSignals::name(stopped_by))
          << " at t = " << sim_.time() << " s (step " << sim_.step_count()
          << "); outputs and checkpoint are consistent. Continue with: tms-fire --resume " << dir_.string() << "\n";
      return stopped_by < 0 ? exit_wall_limit : 128 + stopped_by;
    }
    if (sim_.step_count() == first_step) {  // nothing ran (resumed a finished run)
      flush();
      save_checkpoint();
      writer_.drain();
    }
    const Observation fin = observe(sim_, st_.reference, sim_.time(), furnace_.temperature(sim_.time()), plan_.unscaled_radius);
    *opt_.out << summary_line(sim_.size(), sim_.time(), w.wall, steps_run, fin) << timing;
    if (sc_.output.plots) make_plots(dir_, opt_.quiet, err);
    *opt_.out << "tms-fire: outputs in " << dir_.string() << "\n";
    return exit_ok;
  }

 private:
  // The steps; returns 0 at the end, the signal's number, or -1 at the wall-time limit.
  int loop(std::size_t first_step, Clock::time_point wall0, WallTime& w) {
    const std::size_t end = plan_.total_steps;
    auto last_progress = wall0;
    while (sim_.step_count() < end) {
      sim_.step();
      const std::size_t s = sim_.step_count();
      const bool at_end = s == end;
      const Outputs out{s % plan_.series_every == 0 || at_end, plan_.profile_steps.count(s) > 0,
                        (plan_.vtu_every && s % plan_.vtu_every == 0) || at_end, plan_.csv_every && (s % plan_.csv_every == 0 || at_end)};
      const auto o0 = Clock::now();
      if (out.any()) last_ = record(s, out);
      w.observe += std::chrono::duration<double>(Clock::now() - o0).count();
      const bool wall_limit = opt_.max_wall_time > 0 && std::chrono::duration<double>(o0 - wall0).count() >= opt_.max_wall_time;
      const int signal = StopSignals::requested() ? StopSignals::requested()
                         : opt_.stop_after_steps && s - first_step >= opt_.stop_after_steps ? SIGINT
                                                                                           : 0;
      const bool stop = signal || wall_limit;
      const bool checkpoint = (plan_.checkpoint_every && s % plan_.checkpoint_every == 0) || at_end || stop;
      if (checkpoint || out.vtu) flush();
      if (checkpoint) {
        const auto c0 = Clock::now();
        save_checkpoint();
        w.checkpoint += std::chrono::duration<double>(Clock::now() - c0).count();
      }
      const auto now = Clock::now();
      w.outputs += std::chrono::duration<double>(now - o0).count();
      if (stop && !at_end) return signal ? signal : -1;
      if (!opt_.quiet && std::chrono::duration<double>(now - last_progress).count() >= 2.0) {
        last_progress = now;
        const double rate = static_cast<double>(s - first_step) / std::chrono::duration<double>(now - wall0).count();
        *opt_.err << progress_line(sim_.time(), sc_.total_time(), furnace_.temperature(sim_.time()), rate,
                                   static_cast<double>(end - s) / rate, last_, sim_.heat_substeps().last)
                  << std::flush;
      }
    }
    return 0;
  }

  // Observes step `step` and queues its outputs. All of them are formatted and checked before any is
  // kept, so a value that is not finite (NonFiniteValue) leaves the tables as they were.
  Observation record(std::size_t step, Outputs what) {
    // a series row comes from backend reductions; the particles come to the host only for profiles
    // and snapshots, the contact list only for the outputs that need every contact
    const tms::ParticleSet p = what.vtu || what.csv ? sim_.particles() : what.profile ? sim_.particle_geometry() : tms::ParticleSet{};
    const auto recs = what.profile || what.vtu ? sim_.contacts() : decltype(sim_.contacts()){};
    if (what.vtu || what.csv) check_state(p);
    const double t = sim_.time();
    Observation ob;
    try {
      ob = observe(sim_, st_.reference, t, furnace_.temperature(t), plan_.unscaled_radius);
    } catch (const std::runtime_error& e) {  // sample_dimensions: positions or radii not finite
      throw NonFiniteValue(e.what(), "the sample's size", cause::motion);
    }
    std::string series, defects, profiles, histograms, section;
    if (what.series) {
      series = series_row(st_.series, ob);
      defects = defect_rows(st_.defects, t, sim_, st_.pores);
    }
    if (what.profile) {
      profiles = profile_rows(st_.profiles, t, tms::radial_profile(p, recs, ob.dims, static_cast<std::size_t>(sc_.output.probe_count)));
      histograms = histogram_rows(st_.histograms, t, tms::neck_histogram(p, recs, static_cast<std::size_t>(sc_.output.histogram_bins), 1.0));
      section = section_rows(st_.section, t, p, tms::particle_neck_ratios(p, recs), ob.dims.centre, 2.0 * plan_.unscaled_radius,
                             st_.reference.initial_density);
    }
    tms::VtuFields fields;
    if (what.vtu) {
      const auto z = tms::coordination_numbers(p.size(), recs);
      fields.coordination.assign(z.begin(), z.end());
      fields.neck_ratio = tms::particle_neck_ratios(p, recs);
      for (double r : fields.neck_ratio)
        if (!std::isfinite(r)) throw NonFiniteValue("a neck ratio in the snapshot is not finite", "the snapshot", cause::contacts);
    }
    // every value checked: keep them
    if (what.series) {
      st_.series.rows() += series;
      st_.defects.rows() += defects;
      st_.reference.last_density = ob.density_bulk;
      st_.reference.last_time = t;
    }
    st_.profiles.rows() += profiles;
    st_.histograms.rows() += histograms;
    st_.section.rows() += section;
    if (what.vtu) {
      std::string name;
      if constexpr (requires { sim_.write_pieces(dir_, step, true); }) {  // under mpirun: a piece per rank, a .pvtu
        name = snapshot_name(step, "pvtu");
        const bool material = std::any_of(p.material.begin(), p.material.end(), [](int m) { return m != 0; });
        writer_.submit([path = dir_ / name, text = sim_.write_pieces(dir_, step, material)] { tms::write_file_atomic(path, text); });
      } else {
        name = snapshot_name(step, "vtu");
        writer_.submit([path = dir_ / name, p, f = std::move(fields)] { tms::write_vtu(path, p, f); });
      }
      st_.snapshots.push_back({t, name});
      if constexpr (Sim::has_walls) {  // the walls where they are now, part 1 of the same time in the PVD
        const std::string walls = wall_snapshot_name(step);
        writer_.submit([path = dir_ / walls, text = tms::walls_vtp_text(sim_.walls().set(), sim_.walls().reports(),
                                                                       tms::bounding_box(p))] {
          tms::write_file_atomic(path, text);
        });
        st_.snapshots.push_back({t, walls, 1});
      }
    }
    if (what.csv) writer_.submit([path = dir_ / snapshot_name(step, "csv"), p] { tms::io::write_particle_csv(path, p); });
    return ob;
  }

  // The tables so far and the PVD index, after the snapshots queued before them.
  void flush() {
    std::vector<std::pair<std::filesystem::path, std::string>> files;
    for (const Table* t : st_.tables()) files.emplace_back(dir_ / t->file(), t->text());
    writer_.submit([files = std::move(files), pvd = dir_ / pvd_file, snapshots = st_.snapshots] {
      for (const auto& [path, text] : files) tms::write_file_atomic(path, text);
      tms::write_pvd(pvd, snapshots);
    });
  }

  void save_checkpoint() {
    auto cp = sim_.checkpoint();
    check_state(cp.particles);  // never a non-finite state in a checkpoint
    last_checkpoint_time_ = cp.time;
    writer_.submit([path = dir_ / checkpoint_file, cp = std::move(cp), sig = signature_, blob = st_.serialise()] {
      tms::write_checkpoint(path, cp, sig, blob);
    });
  }

  // A failure mid-run: the tables up to the last valid row, then the message.
  int stop_on_failure(const std::string& what, bool name_step) {
    flush();
    writer_.drain();
    std::ostream& err = *opt_.err;
    err << "tms-fire: stopped";
    if (name_step) err << " at step " << sim_.step_count() << " (t = " << sim_.time() << " s)";
    err << ": " << what << "\ntms-fire: ";
    if (st_.reference.last_time >= 0) err << "the tables in " << dir_.string() << " hold every row up to t = " << st_.reference.last_time << " s; ";
    if (last_checkpoint_time_ >= 0)
      err << "the last checkpoint (t = " << last_checkpoint_time_ << " s) is valid, but resuming it would come here again: ";
    err << "change the scenario and start again (with --overwrite)\n";
    return exit_error;
  }

  Sim& sim_;
  const Options& opt_;
  const tms::Scenario& sc_;
  const Plan& plan_;
  const typename Heat::Params& heat_;
  RunState& st_;
  std::filesystem::path dir_;
  std::string signature_;
  tms::FurnaceProgram furnace_;
  double last_checkpoint_time_;
  Observation last_{};  // the latest observation, for the progress line (also before the first series row)
  tms::BackgroundWriter writer_;  // last: drained (destroyed) before the members its jobs use
};

}  // namespace fire
