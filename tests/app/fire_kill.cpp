// fire_kill: tms-fire killed with SIGKILL at random (seeded) moments, then resumed, ends with the same
// bits as an uninterrupted run: series, profiles, histograms, section, PVD, every VTU and particle CSV
// snapshot and the checkpoint, byte for byte, and no temporary left. Also SIGTERM and SIGHUP: a clean
// stop (a message, a final checkpoint, the exit codes 143 and 129) that resumes to the same bits. And
// two SIGKILL trials of the same body in a die, on a hot substrate, under a punch ([[walls]]): the walls'
// snapshots (walls_<step>.vtp) and their series columns too.
//
//   tms_fire_kill TMS_FIRE WORK_DIR [SEED] [TRIALS]
//
// The kill moments are fractions of the uninterrupted run's wall time, so the test means the same on a
// slow or a loaded machine. A run killed before its first checkpoint is started again with --overwrite
// (what its message says). Exit code 0 when every trial matches; each failure is printed.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "process.hpp"

namespace {

using namespace fire_test;

int failures = 0;

void fail(const std::string& what) {
  std::printf("FAIL: %s\n", what.c_str());
  ++failures;
}

const char* scenario_text =
    "[sample]\nsource = 'file'\nfile = 'lattice.csv'\nouter_layer = 'shell'\n"
    "[scaling]\nexperimental_diameter = 5e-3\n"
    "[furnace]\ninitial_temperature = 1500\nhold_temperature = 1623.15\nhold_time = 60\n"  // sintering from the start
    "[time]\ntime_step = 5e-3\n"
    "[output]\nseries_interval = 0.05\nprofile_times = [10, 30]\nvtu_interval = 0.5\ncsv_interval = 1000\n"
    "checkpoint_interval = 0.25\nprobe_count = 3\nplots = false\n";

// The same run, shorter, with walls: a die fitted to the body, a substrate at the hold temperature that
// the powder sinters to, and a punch holding 30 MPa on its top.
const char* walls_text =
    "[[walls]]\nshape = 'cylinder'\nplace = 'touching'\nyoungs_modulus = 'rigid'\nfriction = 0.3\n"
    "[[walls]]\nshape = 'plane'\nplace = 'touching'\nthermal = 'isothermal'\ntemperature = 'hold'\nconductivity = 7.0\n"
    "sinters = true\n"
    "[[walls]]\nshape = 'disc'\npoint = [0, 0, 2e-6]\nnormal = [0, 0, -1]\nradius = 1.5e-6\nplace = 'touching'\n"
    "motion = 'pressure'\npressure = 30e6\narea = 2e-12\napproach_speed = 1e-7\nmass = 500.0\nyoungs_modulus = 'rigid'\n"
    "friction = 0.3\n";

struct Fire {
  std::string binary;
  fs::path work;
  double limit = 300;  // [s] for any one process
  int serial = 0;

  Ended run(const std::vector<std::string>& args) { return fire_test::run(command(args), log(), limit); }
  Child start(const std::vector<std::string>& args) { return spawn(command(args), log()); }
  std::vector<std::string> command(std::vector<std::string> args) const {
    args.insert(args.begin(), binary);
    args.push_back("-q");
    return args;
  }
  fs::path log() { return work / "logs" / std::to_string(++serial); }
};

// Resumes `dir` until it is done; a folder without a checkpoint yet starts again with --overwrite.
bool finish(Fire& fire, const fs::path& dir, const fs::path& scenario) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    Ended e = fire.run({"--resume", dir.string()});
    if (e.code == 0) return true;
    if (e.code == 2 && (e.err.find("before its first checkpoint") != std::string::npos ||
                        e.err.find("not a tms-fire output folder") != std::string::npos)) {
      // as the message says: the folder's resolved scenario (the same run), or the scenario itself
      // when the kill came before even that was written
      const fs::path resolved = dir / "scenario.resolved.toml";
      e = fire.run({(fs::exists(resolved) ? resolved : scenario).string(), "--out", dir.string(), "--overwrite"});
      if (e.code == 0) return true;
    }
    fail(dir.string() + ": could not finish (exit " + std::to_string(e.code) + "): " + e.err);
    return false;
  }
  return false;
}

void compare(const fs::path& ref, const fs::path& dir, const std::string& trial) {
  const auto a = files_of(ref), b = files_of(dir);
  for (const auto& [name, bytes] : a) {
    const auto it = b.find(name);
    if (it == b.end()) fail(trial + ": " + name + " is missing");
    else if (it->second != bytes) fail(trial + ": " + name + " differs from the uninterrupted run");
  }
  for (const auto& [name, bytes] : b)
    if (!a.count(name)) fail(trial + ": " + name + " is extra");
  for (const auto& t : temporaries(dir)) fail(trial + ": temporary " + t + " left");
}

// `trials` runs of `scenario` killed with SIGKILL at random moments (the first run and its resumption),
// each then finished and compared with the uninterrupted run `ref` (which took `ref_seconds`).
void kill_trials(Fire& fire, const fs::path& scenario, const fs::path& ref, double ref_seconds, int trials, const std::string& name,
                 Random& rng, std::uint64_t seed) {
  for (int k = 0; k < trials; ++k) {
    const fs::path dir = fire.work / (name + std::to_string(k));
    const std::string trial = "SIGKILL trial " + name + std::to_string(k) + " (seed " + std::to_string(seed) + ")";
    std::vector<double> at;
    double left = ref_seconds;  // about what the run has still to do
    for (int n = 0; n < 2; ++n) {
      const double moment = (0.02 + 0.8 * rng.uniform()) * left;
      left -= moment;
      Child c = n == 0 ? fire.start({scenario.string(), "--out", dir.string()}) : fire.start({"--resume", dir.string()});
      std::this_thread::sleep_for(std::chrono::duration<double>(moment));
      kill(c.pid, SIGKILL);
      const Ended e = wait(c, fire.limit);
      at.push_back(e.signal == SIGKILL ? moment : -1);  // -1: it ended (or failed) before the kill
      if (n == 1 && e.signal != SIGKILL && e.code != 0 && e.code != 2) fail(trial + ": the resumed run failed: " + e.err);
    }
    std::printf("%s: killed at %.3f s and %.3f s of wall time (-1: not killed)\n", trial.c_str(), at[0], at[1]);
    if (finish(fire, dir, scenario)) compare(ref, dir, trial);
  }
}

// The uninterrupted run of `scenario` into `dir`; its wall time, or -1 (a failure) if it failed.
double uninterrupted(Fire& fire, const fs::path& scenario, const fs::path& dir) {
  const Ended ref = fire.run({scenario.string(), "--out", dir.string()});
  if (ref.code != 0) {
    fail("the uninterrupted run " + dir.string() + ": exit " + std::to_string(ref.code) + ": " + ref.err);
    return -1;
  }
  std::printf("uninterrupted run %s: %.2f s, %zu files\n", dir.filename().c_str(), ref.seconds, files_of(dir).size());
  return ref.seconds;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: tms_fire_kill TMS_FIRE WORK_DIR [SEED] [TRIALS]\n");
    return 2;
  }
  Fire fire{argv[1], fs::absolute(argv[2])};
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 18;
  const int trials = argc > 4 ? std::atoi(argv[4]) : 5;
  Random rng{seed};
  fs::remove_all(fire.work);
  fs::create_directories(fire.work / "logs");
  write(fire.work / "lattice.csv", lattice_csv(4, 7, 3.6));
  const fs::path scenario = fire.work / "kill.toml";
  write(scenario, scenario_text);

  const double ref_seconds = uninterrupted(fire, scenario, fire.work / "ref");
  if (ref_seconds < 0) return 1;

  // SIGKILL at random moments, in the first run and in a resumed one
  kill_trials(fire, scenario, fire.work / "ref", ref_seconds, trials, "kill", rng, seed);

  // the same with walls (two trials: the walls' own state is what they add)
  const fs::path walled = fire.work / "walls.toml";
  std::string text = scenario_text;
  text.replace(text.find("hold_time = 60"), 14, "hold_time = 15");
  write(walled, text + walls_text);
  if (const double s = uninterrupted(fire, walled, fire.work / "ref-walls"); s > 0)
    kill_trials(fire, walled, fire.work / "ref-walls", s, 2, "walls", rng, seed);

  // SIGTERM and SIGHUP: a clean stop once the run steps (series.csv is written at step 0)
  for (const int sig : {SIGTERM, SIGHUP}) {
    const std::string name = sig == SIGTERM ? "SIGTERM" : "SIGHUP";
    const fs::path dir = fire.work / name;
    Child c = fire.start({scenario.string(), "--out", dir.string()});
    while (!fs::exists(dir / "series.csv") &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count() < fire.limit)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::duration<double>(0.2 * ref_seconds));
    kill(c.pid, sig);
    const Ended e = wait(c, fire.limit);
    const int expected = 128 + sig;
    if (e.code == 0) {
      std::printf("%s: the run ended before the signal; not tested (machine too fast for the scenario?)\n", name.c_str());
      fail(name + ": the run ended before the signal");
      continue;
    }
    if (e.code != expected) fail(name + ": exit " + std::to_string(e.code) + " (signal " + std::to_string(e.signal) +
                                 "), expected " + std::to_string(expected) + ": " + e.err);
    if (e.err.find("interrupted by " + name) == std::string::npos || e.err.find("--resume") == std::string::npos)
      fail(name + ": no stop message with the resume hint: " + e.err);
    if (!fs::exists(dir / "checkpoint.bin")) fail(name + ": no final checkpoint");
    std::printf("%s: exit %d after %.2f s: %s", name.c_str(), e.code, e.seconds, e.err.c_str());
    if (finish(fire, dir, scenario)) compare(fire.work / "ref", dir, name);
  }
  std::printf("%s: %d failure(s)\n", failures ? "FAILED" : "passed", failures);
  return failures ? 1 : 0;
}
