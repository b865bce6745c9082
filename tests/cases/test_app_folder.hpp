// tms-fire's output folder and resume (issue 18): nothing overwritten by accident, every run
// resumable (also with a relative sample file, from a moved folder, after the body sintered), a lock
// against a second tms-fire, the temporaries a killed run left cleaned safely. In process, on the
// ~250-particle lattice of test_app_fire.hpp; signals and SIGKILL run the binary (tests/app/).
#pragma once

#if !defined(__CUDACC__) && !defined(THRUST_DEVICE_SYSTEM) && __has_include(<toml++/toml.h>)

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "test_app_fire.hpp"

TEST_CASE("tms-fire: a run with a relative sample file resumes, also from a moved folder, and its resolved file reruns") {
  using namespace tms_test_fire;
  const auto d = dir("relative");
  const fs::path rel = fs::relative(scenario(d), fs::current_path());  // "file = 'lattice.csv'" relative to it
  REQUIRE(rel.is_relative());
  auto o = options(rel, d / "straight");
  REQUIRE(tms_test_fire::run(o).code == fire::exit_ok);
  o.out_dir = (d / "broken").string();
  o.stop_after_steps = 67;
  REQUIRE(tms_test_fire::run(o).code == fire::exit_interrupted);
  fs::rename(d / "broken", d / "moved");
  fire::Options resume;
  resume.resume_dir = (d / "moved").string();
  const auto r = tms_test_fire::run(resume);
  INFO(r.err);
  REQUIRE(r.code == fire::exit_ok);
  for (const char* f : {"series.csv", "profiles.csv", "particles_000000120.vtu"})
    CHECK_MESSAGE(tms::read_file(d / "straight" / f) == tms::read_file(d / "moved" / f), f);
  CHECK(tms::read_scenario(d / "moved" / "scenario.resolved.toml").sample.file == (d / "lattice.csv").string());
  const auto again = tms_test_fire::run(options(d / "moved" / "scenario.resolved.toml", d / "rerun"));
  CHECK(again.code == fire::exit_ok);
  CHECK(tms::read_file(d / "straight" / "series.csv") == tms::read_file(d / "rerun" / "series.csv"));
}

TEST_CASE("tms-fire: a read body that sinters before the stop resumes bit-identically (S_a, S_l kept)") {
  using namespace tms_test_fire;
  const auto d = dir("sintering-resume");
  // above T_min from the start: the necks grow and the body shrinks before the stop, so its enclosing
  // cylinder (d_num, hence S_a and S_l) differs from the green body's
  auto o = options(scenario(d), d / "straight", {"furnace.initial_temperature=1500"});
  REQUIRE(tms_test_fire::run(o).code == fire::exit_ok);
  o.out_dir = (d / "broken").string();
  o.stop_after_steps = 67;
  REQUIRE(tms_test_fire::run(o).code == fire::exit_interrupted);
  fire::Options resume;
  resume.resume_dir = (d / "broken").string();
  REQUIRE(tms_test_fire::run(resume).code == fire::exit_ok);
  for (const char* f : {"series.csv", "particles_000000120.vtu", "checkpoint.bin"})
    CHECK_MESSAGE(tms::read_file(d / "straight" / f) == tms::read_file(d / "broken" / f), f);
}

TEST_CASE("tms-fire: an output folder is never reused by accident") {
  using namespace tms_test_fire;
  const auto d = dir("folder");
  const auto sc = scenario(d);
  auto o = options(sc, d / "run", {"furnace.hold_time=2"});
  o.stop_after_steps = 130;  // snapshots at steps 0, 40, 80 and 120
  REQUIRE(tms_test_fire::run(o).code == fire::exit_interrupted);
  REQUIRE(fs::exists(d / "run" / "particles_000000120.vtu"));
  const auto before = files_of(d / "run");
  // the same command again: refused, the interrupted run intact
  o.stop_after_steps = 0;
  auto r = tms_test_fire::run(o);
  CHECK(r.code == fire::exit_usage);
  CHECK(contains(r.err, "not empty"));
  CHECK(contains(r.err, "--resume"));
  CHECK(contains(r.err, "--overwrite"));
  CHECK(files_of(d / "run") == before);
  // a dry run refuses it as the run does, and writes nothing
  o.dry_run = true;
  CHECK(tms_test_fire::run(o).code == fire::exit_usage);
  o.dry_run = false;
  // a run that fails at once, even with --overwrite, leaves it intact (and resumable)
  auto bad = options(sc, d / "run", {"furnace.hold_time=2", "sample.file=missing.csv"});
  bad.overwrite = true;
  r = tms_test_fire::run(bad);
  CHECK(r.code == fire::exit_error);
  CHECK(contains(r.err, "missing.csv"));
  CHECK(files_of(d / "run") == before);
  auto unstable = options(sc, d / "run", {"furnace.hold_time=2", "scaling.length_scaling=1"});
  unstable.overwrite = true;
  CHECK(tms_test_fire::run(unstable).code == fire::exit_error);
  CHECK(files_of(d / "run") == before);
  // --overwrite replaces exactly the earlier run's files: its stale snapshots go, a user's file stays
  tms::write_file_atomic(d / "run" / "notes.txt", "mine");
  auto shorter = options(sc, d / "run", {"furnace.hold_time=0.2"});
  shorter.overwrite = true;
  r = run_loud(shorter);
  INFO(r.err);
  REQUIRE(r.code == fire::exit_ok);
  CHECK(contains(r.err, "kept 1 files tms-fire did not write (e.g. notes.txt)"));
  CHECK(tms::read_file(d / "run" / "notes.txt") == "mine");
  CHECK(fs::exists(d / "run" / "particles_000000040.vtu"));
  CHECK_FALSE(fs::exists(d / "run" / "particles_000000120.vtu"));  // the earlier, longer run's snapshots
  CHECK_FALSE(fs::exists(d / "run" / "particles_000000080.vtu"));
  CHECK_FALSE(fs::exists(d / "run" / "particles_000000120.csv"));
  // --overwrite never touches a folder that holds no run
  fs::create_directories(d / "mine");
  tms::write_file_atomic(d / "mine" / "series.csv", "my own table");
  tms::write_file_atomic(d / "mine" / "thesis.tex", "x");
  auto other = options(sc, d / "mine");
  other.overwrite = true;
  r = tms_test_fire::run(other);
  CHECK(r.code == fire::exit_usage);
  CHECK(contains(r.err, "no tms-fire run wrote"));
  CHECK(tms::read_file(d / "mine" / "series.csv") == "my own table");
  // an empty folder is fine
  fs::create_directories(d / "empty");
  CHECK(tms_test_fire::run(options(sc, d / "empty", {"furnace.hold_time=0.1"})).code == fire::exit_ok);
}

TEST_CASE("tms-fire: a second tms-fire on a folder that one writes to is refused") {
  using namespace tms_test_fire;
  const auto d = dir("lock");
  fs::create_directories(d / "busy");
  const int fd = ::open((d / "busy").c_str(), O_RDONLY | O_DIRECTORY);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);  // as a running tms-fire holds it
  const auto r = tms_test_fire::run(options(scenario(d), d / "busy", {"furnace.hold_time=0.1"}));
  ::close(fd);
  CHECK(r.code == fire::exit_usage);
  CHECK(contains(r.err, "another tms-fire is writing to this folder"));
}

TEST_CASE("tms-fire: temporaries a killed run left are removed on resume: only tms-fire's, only of ended processes") {
  using namespace tms_test_fire;
  const auto d = dir("temporaries");
  auto o = options(scenario(d), d / "run");
  o.stop_after_steps = 67;
  REQUIRE(tms_test_fire::run(o).code == fire::exit_interrupted);
  const long dead = dead_pid();
  REQUIRE(dead > 0);
  const auto run_dir = d / "run";
  const std::string ours = "particles.pvd.tmp." + std::to_string(dead);
  const std::string live = "series.csv.tmp." + std::to_string(::getppid());  // a process that is alive
  const std::string foreign = "notes.txt.tmp." + std::to_string(dead);
  for (const auto& n : {ours, live, foreign}) std::ofstream(run_dir / n) << "x";
  fire::Options resume;
  resume.resume_dir = run_dir.string();
  const auto r = run_loud(resume);
  INFO(r.err);
  REQUIRE(r.code == fire::exit_ok);
  CHECK(contains(r.err, "removed 1 temporaries that a killed run left"));
  CHECK_FALSE(fs::exists(run_dir / ours));
  CHECK(fs::exists(run_dir / live));
  CHECK(fs::exists(run_dir / foreign));
}

#endif
