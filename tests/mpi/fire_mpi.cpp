// fire_mpi: tms-fire under mpiexec (a tms-fire built with TMS_ENABLE_MPI, fire_mpi.hpp), as a user runs it:
//   1. the default scenario, shortened, on 1 and on 3 ranks: every table, the PVD index and the checkpoint
//      byte for byte the same; every .pvtu's pieces exist, declare the arrays the .pvtu lists, and hold
//      every particle once (their point counts sum to the particle count);
//   2. a longer run on 2 ranks stopped by SIGTERM sent to rank 1 alone: every rank stops after the same
//      step (exit code 143, the message from rank 0), and its checkpoint resumed on 3 ranks ends with the
//      bytes of the uninterrupted run on 1 rank (tables, PVD, checkpoint);
//   3. a scenario that does not exist, on 3 ranks: exit code 2, one message, no hang;
//   4. where a tms-fire built without MPI is given (and exists): its tables of run 1 are the same bytes
//      too, and so is its checkpoint's state (the particles, contacts, clock; the run's own state in it
//      lists .vtu snapshots where a run under mpiexec lists .pvtu).
//
//   tms_fire_mpi MPIEXEC TMS_FIRE WORK_DIR [PLAIN_TMS_FIRE]
//
// Exit code 0 when every check holds; each failure is printed.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <tms/contact/tms_law.hpp>
#include <tms/io/checkpoint.hpp>

#include "process.hpp"

namespace {

using namespace fire_test;

int failures = 0;
void check(bool ok, const std::string& what) {
  if (!ok) std::printf("FAIL: %s\n", what.c_str()), ++failures;
}

std::string mpiexec, fire;
const std::vector<std::string> shortened = {"--set", "output.plots=false", "--set", "output.vtu_interval=1", "--set",
                                            "output.checkpoint_interval=1", "--set", "output.profile_times=[1, 2]"};

std::vector<std::string> command(int ranks, std::vector<std::string> args) {
  std::vector<std::string> c{mpiexec, "-n", std::to_string(ranks), fire};
  c.insert(c.end(), args.begin(), args.end());
  return c;
}
std::vector<std::string> fresh(int ranks, double hold_time, const fs::path& out) {
  std::vector<std::string> a = shortened;
  a.insert(a.end(), {"--set", "furnace.hold_time=" + std::to_string(hold_time), "--out", out.string(), "--quiet"});
  return command(ranks, a);
}

// A checkpoint's state (particles, contacts, wall contacts, clock) as bytes, without the run's own.
std::string checkpoint_state(const fs::path& file) {
  return tms::checkpoint_bytes(tms::read_checkpoint<tms::TmsContact<>::State>(file));
}

// The files two runs must share byte for byte: the tables, the PVD index and the checkpoint (with a plain
// tms-fire, which lists .vtu snapshots: its state), the resolved scenario.
void same_outputs(const fs::path& a, const fs::path& b, const std::string& what, bool plain = false) {
  if (plain)
    check(checkpoint_state(a / "checkpoint.bin") == checkpoint_state(b / "checkpoint.bin"), what + ": the checkpoints' states differ");
  for (const char* f : {"series.csv", "profiles.csv", "neck_histogram.csv", "section.csv", "particles.pvd", "checkpoint.bin",
                        "scenario.resolved.toml"}) {
    if (plain && (std::string(f) == "particles.pvd" || std::string(f) == "checkpoint.bin")) continue;
    check(fs::exists(a / f) && fs::exists(b / f), what + ": " + f + " missing");
    check(read(a / f) == read(b / f), what + ": " + f + " differs");
  }
}

// Every .pvtu of a folder: its pieces exist and declare its arrays, their points sum to `particles`.
void check_pvtu(const fs::path& dir, std::size_t particles) {
  std::size_t count = 0;
  const std::regex piece_re("<Piece Source=\"([^\"]+)\"/>"), points_re("NumberOfPoints=\"([0-9]+)\"");
  const std::regex pdecl_re("<PDataArray type=\"([^\"]+)\" Name=\"([^\"]+)\""), decl_re("<DataArray type=\"([^\"]+)\" Name=\"([^\"]+)\"");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".pvtu") continue;
    ++count;
    const std::string text = read(e.path());
    std::vector<std::string> declared;
    for (std::sregex_iterator m(text.begin(), text.end(), pdecl_re), end; m != end; ++m) declared.push_back((*m)[1].str() + " " + (*m)[2].str());
    std::size_t points = 0, pieces = 0;
    for (std::sregex_iterator m(text.begin(), text.end(), piece_re), end; m != end; ++m, ++pieces) {
      const fs::path piece = dir / (*m)[1].str();
      check(fs::exists(piece), e.path().filename().string() + ": its piece " + piece.filename().string() + " is missing");
      const std::string p = read(piece);
      std::smatch n;
      if (std::regex_search(p, n, points_re)) points += std::stoul(n[1].str());
      std::vector<std::string> arrays;  // the point data's (before <Points>)
      const std::string data = p.substr(0, p.find("<Points>"));
      for (std::sregex_iterator m2(data.begin(), data.end(), decl_re), end2; m2 != end2; ++m2) arrays.push_back((*m2)[1].str() + " " + (*m2)[2].str());
      check(arrays == declared, piece.filename().string() + ": its arrays are not the .pvtu's");
    }
    check(pieces > 0, e.path().filename().string() + ": no pieces");
    check(points == particles, e.path().filename().string() + ": " + std::to_string(points) + " points in its pieces, " +
                                   std::to_string(particles) + " particles");
  }
  check(count > 2, dir.string() + ": fewer than 3 .pvtu snapshots");
}

// The pid of rank `rank` among mpiexec's children (OMPI_COMM_WORLD_RANK, or PMI_RANK), or -1.
pid_t rank_pid(pid_t launcher, int rank) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string pid, comm, state;
    long parent = 0;
    if (!(stat >> pid >> comm >> state >> parent) || parent != launcher) continue;
    const std::string env = read(e.path() / "environ");
    for (const char* key : {"OMPI_COMM_WORLD_RANK=", "PMI_RANK="}) {
      const std::size_t at = env.find(key);
      if (at != std::string::npos && std::atoi(env.c_str() + at + std::strlen(key)) == rank) return std::stoi(name);
    }
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: tms_fire_mpi MPIEXEC TMS_FIRE WORK_DIR [PLAIN_TMS_FIRE]\n");
    return 2;
  }
  mpiexec = argv[1], fire = argv[2];
  const fs::path work = argv[3];
  fs::remove_all(work);
  fs::create_directories(work);

  // 1. 1 and 3 ranks: the same bytes.
  const Ended one = run(fresh(1, 4, work / "one"), work / "one", 300), three = run(fresh(3, 4, work / "three"), work / "three", 300);
  check(one.code == 0 && three.code == 0, "the short runs: exit codes " + std::to_string(one.code) + " and " +
                                              std::to_string(three.code) + "\n" + one.err + three.err);
  same_outputs(work / "one", work / "three", "1 against 3 ranks");
  const std::string series = read(work / "one" / "series.csv");
  check(std::count(series.begin(), series.end(), '\n') > 4, "series.csv has too few rows");
  check_pvtu(work / "three", 3002);

  // 2. 2 ranks stopped by SIGTERM to rank 1, resumed on 3 ranks: the uninterrupted run's bytes.
  const Ended whole = run(fresh(1, 20, work / "whole"), work / "whole", 300);
  check(whole.code == 0, "the uninterrupted run: exit code " + std::to_string(whole.code) + "\n" + whole.err);
  Child c = spawn(fresh(2, 20, work / "parts"), work / "parts");
  pid_t victim = -1;
  for (int k = 0; k < 30000 && (victim < 0 || !fs::exists(work / "parts" / "checkpoint.bin")); ++k) {
    if (victim < 0) victim = rank_pid(c.pid, 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  check(victim > 0, "rank 1 of the 2-rank run not found");
  if (victim > 0) kill(victim, SIGTERM);
  const Ended parts = wait(c, 300);
  check(parts.code == 143, "SIGTERM to rank 1: exit code " + std::to_string(parts.code) + " (expected 143)\n" + parts.err);
  check(parts.err.find("interrupted by SIGTERM") != std::string::npos, "SIGTERM to rank 1: no message from rank 0\n" + parts.err);
  const Ended resumed = run(command(3, {"--resume", (work / "parts").string(), "--quiet"}), work / "resumed", 300);
  check(resumed.code == 0, "the 3-rank resume: exit code " + std::to_string(resumed.code) + "\n" + resumed.err);
  same_outputs(work / "whole", work / "parts", "2 ranks stopped and resumed on 3 against 1 rank uninterrupted");

  // 3. bad input: one message, exit code 2.
  const Ended bad = run(command(3, {(work / "no_such.toml").string(), "--out", (work / "bad").string()}), work / "bad", 120);
  check(!bad.timed_out, "bad input: the ranks hang");
  check(bad.code == 2, "bad input: exit code " + std::to_string(bad.code) + " (expected 2)");
  std::size_t messages = 0;
  for (std::size_t at = bad.err.find("tms-fire:"); at != std::string::npos; at = bad.err.find("tms-fire:", at + 1)) ++messages;
  check(messages == 1 && bad.err.find("no_such.toml: no such file") != std::string::npos,
        "bad input: expected one message naming the file\n" + bad.err);
  check(!fs::exists(work / "bad"), "bad input: an output folder was made");

  // 4. a plain tms-fire: the same bytes.
  const bool plain = argc == 5 && fs::exists(argv[4]);
  if (plain) {
    std::vector<std::string> a{argv[4]};
    const std::vector<std::string> rest = fresh(1, 4, work / "plain");
    a.insert(a.end(), rest.begin() + 4, rest.end());  // the arguments after mpiexec -n 1 TMS_FIRE
    const Ended p = run(a, work / "plain", 300);
    check(p.code == 0, "the plain tms-fire: exit code " + std::to_string(p.code) + "\n" + p.err);
    same_outputs(work / "one", work / "plain", "under mpiexec against a tms-fire without MPI", /*plain=*/true);
  }

  std::printf("%s: %d failure(s); 1 and 3 ranks in %.1f s and %.1f s, 2 ranks stopped at SIGTERM and resumed on 3; %s\n",
              failures ? "FAILED" : "passed", failures, one.seconds, three.seconds,
              plain ? "the same bytes as a tms-fire without MPI" : "no tms-fire without MPI given: not compared with one");
  return failures ? 1 : 0;
}
