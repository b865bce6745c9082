// tms-fire's input and outputs (issue 18): a folder or a device is not a file, every value outside its
// physical range is refused with its key (by the dry run as by the run), the heat-step advice names
// what binds, no non-finite number leaves the program, smaller silent acceptances are refused or said,
// messages keep their content. In process, on the lattice of test_app_fire.hpp; the fuzzing runs the
// binary (tests/app/fire_fuzz.cpp).
#pragma once

#if !defined(__CUDACC__) && !defined(THRUST_DEVICE_SYSTEM) && __has_include(<toml++/toml.h>)

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_app_fire.hpp"

TEST_CASE("tms-fire: a folder or a device is not a scenario, nor a particle file") {
  using namespace tms_test_fire;
  const auto d = dir("not-a-file");
  const auto sc = scenario(d);
  fire::Options o;
  o.dry_run = true;  // before the fix these started the paper-size default
  o.scenario_file = d.string();
  auto r = tms_test_fire::run(o);
  CHECK(r.code == fire::exit_usage);
  CHECK(contains(r.err, "is a folder"));
  o.scenario_file = "/dev/zero";
  r = tms_test_fire::run(o);
  CHECK(r.code == fire::exit_usage);
  CHECK(contains(r.err, "not a regular file"));
  for (const char* f : {"/dev/zero", "/tmp"}) {
    r = tms_test_fire::run(options(sc, d / "out", {std::string("sample.file=") + f}));
    CHECK(r.code == fire::exit_error);
    CHECK(contains(r.err, "is not a regular file"));
  }
}

TEST_CASE("tms-fire: values outside their physical range are refused, by the dry run as by the run") {
  using namespace tms_test_fire;
  const auto d = dir("bounds");
  const auto sc = scenario(d);
  struct Case {
    std::vector<std::string> sets;
    const char* message;
  };
  const std::vector<Case> cases = {
      {{"time.skin=1"}, "skin = 1.0 is out of range"},
      {{"time.skin=2e-7"}, "must be below the particle radius R0"},
      {{"furnace.initial_temperature=20"}, "outside the range of the alumina correlations"},
      {{"furnace.hold_temperature=1e300"}, "hold_temperature = 1e+300 is out of range; allowed: (0.0, 2323.15] K"},
      {{"furnace.hold_temperature=5000"}, "out of range"},
      {{"furnace.hold_temperature=1900"}, "outside the range of the alumina correlations"},
      {{"material.density=1e300"}, "[material] density = 1e+300 is out of range"},
      {{"scaling.area_scaling=1e30"}, "[scaling] area_scaling = 1e+30 is out of range"},
      {{"time.end_time=0.002"}, "0.4 steps"},
      {{"output.series_interval=0.0125"}, "series_interval = 0.0125 s is 2.5 steps"},
      {{"output.profile_times=[0.3, 0.312]"}, "profile_times entry = 0.312 s is 62.4 steps"},
      {{"sample.max_neck_ratio=1.5"}, "unknown key"},
      {{"sintering.max_neck_ratio=1.5"}, "out of range"},
  };
  for (const auto& c : cases) {
    for (bool dry : {true, false}) {
      auto o = options(sc, d / "out", c.sets);
      o.dry_run = dry;
      fs::remove_all(d / "out");
      const auto r = tms_test_fire::run(o);
      INFO(c.sets[0], dry ? " (dry run)" : "", ": ", r.err);
      CHECK(r.code == fire::exit_usage);
      CHECK(contains(r.err, c.message));
      CHECK_FALSE(fs::exists(d / "out"));
    }
  }
  // with constant properties a temperature beyond the correlations is fine
  auto o = options(sc, d / "out", {"material.properties=constant", "furnace.hold_temperature=1900"});
  o.dry_run = true;
  CHECK(tms_test_fire::run(o).code == fire::exit_ok);
}

TEST_CASE("tms-fire: the heat-step advice names what binds: conduction (S_l) or the surface terms (S_a)") {
  using namespace tms_test_fire;
  const auto d = dir("heat-step");
  const auto sc = scenario(d);
  for (bool dry : {true, false}) {
    auto o = options(sc, d / "out", {"scaling.length_scaling=1"});
    o.dry_run = dry;
    auto r = tms_test_fire::run(o);
    CHECK(r.code == fire::exit_error);
    CHECK(contains(r.err, "What binds: conduction through the necks"));
    CHECK(contains(r.err, "[scaling] length_scaling"));
    CHECK_FALSE(contains(r.err, "area_scaling"));
    // radiation at S_a = 1 and 1500 C: a step of 50 ms (elastic limit raised by S_m = 1e21) needs about 90 sub-steps
    o.sets = {"scaling.area_scaling=1", "furnace.hold_temperature=1773.15", "scaling.mass_scale=1e21", "time.time_step=0.05"};
    r = tms_test_fire::run(o);
    CHECK(r.code == fire::exit_error);
    CHECK(contains(r.err, "What binds: radiation and convection"));
    CHECK(contains(r.err, "[scaling] area_scaling"));
    CHECK_FALSE(contains(r.err, "length_scaling"));
    CHECK_FALSE(contains(r.err, "below -"));
  }
}

TEST_CASE("tms-fire: no non-finite number leaves the program") {
  using namespace tms_test_fire;
  const auto d = dir("finite");
  const auto sc = scenario(d);
  // a particle at 1e300 m: refused before anything is written (it gave -nan densities and exit 0)
  std::string csv = lattice_csv() + "1e300,0,0,1.015e-7\n";
  tms::write_file_atomic(d / "far.csv", csv);
  auto r = tms_test_fire::run(options(sc, d / "out", {"sample.file=far.csv"}));
  CHECK(r.code == fire::exit_error);
  CHECK(contains(r.err, "far from the others"));
  CHECK(contains(r.err, "particle 260 of the file"));
  CHECK_FALSE(fs::exists(d / "out"));
  // a ring of particles: the probes at its centre hold no solid; they are left out of profiles.csv
  std::string ring = "x,y,z,radius\n";
  const double R = 1.015e-7, a = 2 * 0.99 * R;
  const int n = 24;
  const double rr = a / (2 * std::sin(3.14159265358979323846 / n));
  for (int k = 0; k < n; ++k)
    ring += tms::detail::format_number(rr * std::cos(2 * 3.14159265358979323846 * k / n)) + "," +
            tms::detail::format_number(rr * std::sin(2 * 3.14159265358979323846 * k / n)) + ",0,1.015e-7\n";
  tms::write_file_atomic(d / "ring.csv", ring);
  r = tms_test_fire::run(options(sc, d / "ring", {"sample.file=ring.csv", "output.probe_count=9"}));
  INFO(r.err);
  REQUIRE(r.code == fire::exit_ok);
  CHECK_FALSE(has_non_finite(d / "ring"));
  std::istringstream profiles(tms::read_file(d / "ring" / "profiles.csv"));
  std::string line;
  std::getline(profiles, line);
  int rows = 0;
  while (std::getline(profiles, line)) ++rows;
  CHECK(rows > 0);
  CHECK(rows < 9 * 3);  // 3 profile times; the empty probes are left out
  // a row with a non-finite value is never formatted: the table, the column and the likely cause
  const fire::Table t = fire::series_table();
  fire::Observation ob;
  ob.density_bulk = std::nan("");
  try {
    (void)fire::series_row(t, ob);
    CHECK(false);
  } catch (const fire::NonFiniteValue& e) {
    CHECK(contains(e.what(), "series.csv column relative_density_bulk = nan"));
    CHECK(contains(e.cause, "sample's size"));
  }
  tms::ParticleSet p;
  p.add({0, 0, 0}, 1e-7);
  p.add({2e-7, 0, 0}, 1e-7, {std::nan(""), 0, 0});
  p.complete();
  CHECK_THROWS_WITH_AS(fire::check_state(p), doctest::Contains("particle 1's velocity is not finite"), fire::NonFiniteValue);
}

TEST_CASE("tms-fire: an instability mid-run stops with the step, what binds, and every valid row written") {
  using namespace tms_test_fire;
  const auto d = dir("mid-run");
  // conduction grows with the necks: a step that needs just under tms-fire's 32 heat sub-steps at the
  // start needs more mid-run (the audit's 8.2, with the sub-steps' bound in place of the explicit limit:
  // S_l 28.8 times that of the explicit case), here at a furnace above T_min from the start; the step
  // that would need them is not taken
  auto o = options(scenario(d), d / "out", {"furnace.initial_temperature=1700", "furnace.hold_temperature=1773.15",
                                            "scaling.length_scaling=4.608e-5", "furnace.hold_time=3"});
  const auto r = tms_test_fire::run(o);
  INFO(r.err);
  CHECK(r.code == fire::exit_error);
  CHECK(contains(r.err, "too large for the heat equation at step "));
  CHECK(contains(r.err, "What binds: conduction"));
  CHECK(contains(r.err, "[scaling] length_scaling"));
  CHECK(contains(r.err, "the last checkpoint (t = "));
  const std::string series = tms::read_file(d / "out" / "series.csv");
  CHECK(contains(series, "\n1,"));   // the run got past the start
  CHECK_FALSE(contains(series, "\n3,"));  // and stopped before the end
  CHECK_FALSE(has_non_finite(d / "out"));
}

TEST_CASE("tms-fire: smaller acceptances are refused or said") {
  using namespace tms_test_fire;
  const auto d = dir("small");
  const auto sc = scenario(d);
  // --max-wall-time nan is no limit no more
  auto o = options(sc, d / "out");
  o.max_wall_time = std::nan("");
  auto r = tms_test_fire::run(o);
  CHECK(r.code == fire::exit_usage);
  CHECK(contains(r.err, "--max-wall-time"));
  // a near-duplicate particle (100 % overlap) is refused, naming both
  tms::write_file_atomic(d / "near.csv", lattice_csv() + "1e-22,0,0,1.015e-7\n");
  r = tms_test_fire::run(options(sc, d / "out", {"sample.file=near.csv"}));
  CHECK(r.code == fire::exit_error);
  CHECK(contains(r.err, "and 260 of the file overlap"));
  CHECK_FALSE(fs::exists(d / "out"));
  // --resume DIR --out X: refused, not ignored
  fire::Options res;
  res.resume_dir = (d / "x").string();
  res.out_dir = (d / "y").string();
  r = tms_test_fire::run(res);
  CHECK(r.code == fire::exit_usage);
  CHECK(contains(r.err, "give no --out"));
  // --set sample.file is taken as in the scenario file: relative to it, not to the working folder
  tms::write_file_atomic(d / "other.csv", lattice_csv());
  r = tms_test_fire::run(options(sc, d / "setfile", {"sample.file=other.csv", "furnace.hold_time=0.1"}));
  CHECK(r.code == fire::exit_ok);
  CHECK(tms::read_scenario(d / "setfile" / "scenario.resolved.toml").sample.file == (d / "other.csv").string());
  // the particle file's temperature column is said to be unused; "1 thread"
  tms::write_file_atomic(d / "hot.csv", "x,y,z,radius,temperature\n0,0,0,1e-7,900\n1.97e-7,0,0,1e-7,900\n");
  auto loud = options(sc, d / "hot", {"sample.file=hot.csv", "sample.outer_layer=shell", "furnace.hold_time=0.1"});
  loud.threads = 1;
  r = run_loud(loud);
  CHECK(r.code == fire::exit_ok);
  CHECK(contains(r.err, "the temperature column of"));
  CHECK(contains(r.err, "(1 thread)"));
  // pores that do not fit: the message names the scenario's keys (allow_overlap is none)
  auto pores = options(sc, d / "pores", {"sample.source=generate", "sample.diameter=1.6e-6", "sample.height=1.6e-6",
                                         "sample.defect_count=200", "sample.defect_radius_min=4e-7",
                                         "sample.defect_radius_max=4e-7", "sample.packing_fraction=0.55",
                                         "scaling.experimental_diameter=1e-2"});
  pores.dry_run = true;
  r = tms_test_fire::run(pores);
  CHECK(r.code == fire::exit_usage);
  CHECK(contains(r.err, "use fewer (defect_count) or smaller pores"));
  CHECK_FALSE(contains(r.err, "allow_overlap"));
}

TEST_CASE("tms-fire: messages keep their content") {
  using namespace tms_test_fire;
  const auto d = dir("messages");
  // a failed rename names the reason, not "Success"
  fs::create_directories(d / "series.csv");
  try {
    tms::write_file_atomic(d / "series.csv", "x");
    CHECK(false);
  } catch (const std::runtime_error& e) {
    CHECK(contains(e.what(), "cannot rename"));
    CHECK_FALSE(contains(e.what(), "Success"));
  }
  // two runs' checkpoint signatures differ within their first 80 characters
  const std::string a = fire::signature("[time]\ntime_step = 0.01\n"), b = fire::signature("[time]\ntime_step = 0.02\n");
  CHECK(a.substr(0, 80) != b.substr(0, 80));
  // the names of a run's own files, and no others
  for (const char* n : {"series.csv", "particles_000000120.vtu", "particles_000000040.csv", "fig3_temperatures.png",
                        "fig8_section_density.png", "necks.png", "checkpoint.bin", "scenario.resolved.toml", "defects.csv"})
    CHECK_MESSAGE(fire::is_run_file(n), n);
  for (const char* n : {"notes.txt", "particles_.vtu", "particles_12a.vtu", "fig.png", "figure_1.png", "fig3_X.png", "series.csv.bak"})
    CHECK_MESSAGE(!fire::is_run_file(n), n);
}

#endif
