// tms-fire end to end (examples/fast_firing/fire_app.hpp): every output of a short run, bad input
// (a clear message, a non-zero code, no half-written output), and checkpoint/resume bit identity
// through the files. A ~250-particle lattice cylinder read from a CSV keeps it to a few seconds.
#pragma once

#if !defined(__CUDACC__) && !defined(THRUST_DEVICE_SYSTEM) && __has_include(<toml++/toml.h>)

#include <doctest/doctest.h>

#include "support/approx.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "../../examples/fast_firing/fire_run.hpp"
#if __has_include(<CLI/CLI.hpp>)
#include "../../examples/fast_firing/fire_cli.hpp"
#endif

namespace tms_test_fire {

inline std::filesystem::path dir(const char* name) {
  const auto d = std::filesystem::temp_directory_path() / ("tms-test-fire-" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A cylinder of a simple cubic lattice, spacing 1.97e-7 m, radius 1.015e-7 m (overlaps 1.5 % of d).
inline std::string lattice_csv() {
  std::string s = "x,y,z,radius\n";
  const double a = 1.97e-7;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int k = 0; k < 7; ++k)
        if (std::hypot(i, j) <= 3.6)
          s += tms::detail::format_number(i * a) + "," + tms::detail::format_number(j * a) + "," +
               tms::detail::format_number(k * a) + ",1.015e-7\n";
  return s;
}

struct Result {
  int code;
  std::string out, err;
};

inline Result run(fire::Options o) {
  std::ostringstream out, err;
  o.out = &out;
  o.err = &err;
  o.quiet = true;
  const int code = fire::run(o);
  return {code, out.str(), err.str()};
}

// The short scenario: 1623 K instantaneous, 0.6 s of 5 ms steps (120 steps), outputs often.
inline std::filesystem::path scenario(const std::filesystem::path& d) {
  tms::write_file_atomic(d / "lattice.csv", lattice_csv());
  tms::write_file_atomic(d / "short.toml",
                         "[sample]\nsource = 'file'\nfile = 'lattice.csv'\nouter_layer = 'shell'\n"
                         "[scaling]\nexperimental_diameter = 5e-3\n"
                         "[furnace]\nhold_time = 0.6\n[time]\ntime_step = 5e-3\n"
                         "[output]\nseries_interval = 0.05\nprofile_times = [0.3]\nvtu_interval = 0.2\n"
                         "csv_interval = 40\ncheckpoint_interval = 0.25\nprobe_count = 3\nplots = false\n");
  return d / "short.toml";
}


namespace fs = std::filesystem;

inline Result run_loud(fire::Options o) {  // as tms_test_fire::run(), with the report on err
  std::ostringstream out, err;
  o.out = &out;
  o.err = &err;
  const int code = fire::run(o);
  return {code, out.str(), err.str()};
}

inline fire::Options options(const fs::path& scenario, const fs::path& out, std::vector<std::string> sets = {}) {
  fire::Options o;
  o.scenario_file = scenario.string();
  o.out_dir = out.string();
  o.sets = std::move(sets);
  return o;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Every file of a folder, name -> bytes.
inline std::map<std::string, std::string> files_of(const fs::path& d) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(d))
    if (e.is_regular_file()) m[e.path().filename().string()] = tms::read_file(e.path());
  return m;
}

// True if some output file holds a non-finite number ("nan", "inf").
inline bool has_non_finite(const fs::path& d) {
  for (const auto& [name, text] : files_of(d)) {
    if (name.ends_with(".bin")) continue;
    std::string lower;
    for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (contains(lower, "nan") || contains(lower, "inf")) return true;
  }
  return false;
}

// A pid no process has now (for a temporary "left by a killed run").
inline long dead_pid() {
  for (long pid = 4194000; pid > 1000; --pid)
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return pid;
  return 0;
}

}  // namespace tms_test_fire

TEST_CASE("tms-fire: a short run writes every output, consistently") {
  const auto d = tms_test_fire::dir("full");
  fire::Options o;
  o.scenario_file = tms_test_fire::scenario(d).string();
  o.out_dir = (d / "out").string();
  const auto r = tms_test_fire::run(o);
  INFO(r.err);
  REQUIRE(r.code == fire::exit_ok);
  for (const char* f : {"scenario.resolved.toml", "series.csv", "profiles.csv", "neck_histogram.csv", "section.csv",
                        "particles.pvd", "particles_000000000.vtu", "particles_000000120.vtu", "particles_000000040.csv",
                        "checkpoint.bin"})
    CHECK_MESSAGE(std::filesystem::exists(d / "out" / f), f);
  // series: header with units, one row per 0.05 s from 0 to 0.6 s, heating from the outside in
  std::istringstream series(tms::read_file(d / "out" / "series.csv"));
  std::string header, line, last;
  std::getline(series, header);
  CHECK(header.rfind("time_s,furnace_K,centre_K,surface_K,mean_K,relative_density_bulk", 0) == 0);
  int rows = 0;
  while (std::getline(series, line)) ++rows, last = line;
  CHECK(rows == 13);
  double v[19];
  std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2],
              &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11], &v[12], &v[13], &v[14], &v[15], &v[16], &v[17],
              &v[18]);
  CHECK(v[0] == tms_test::rel(0.6));
  CHECK(v[1] == tms_test::rel(1623.15));
  CHECK(v[3] > v[2]);                   // surface hotter than centre
  CHECK(v[2] > 298.15);                 // the centre has started to heat
  CHECK(v[9] == tms_test::rel(6 * 0.6).epsilon(0.5));  // lattice coordination (surface particles have fewer)
  // the resolved scenario reruns to the same scenario
  const tms::Scenario a = tms::read_scenario(d / "out" / "scenario.resolved.toml");
  CHECK(a.time.time_step == 5e-3);
  // dry run: prints the derived numbers, writes nothing
  fire::Options dry = o;
  dry.dry_run = true;
  dry.out_dir = (d / "dry").string();
  const auto rd = tms_test_fire::run(dry);
  CHECK(rd.code == fire::exit_ok);
  CHECK(rd.out.find("# S_a") != std::string::npos);
  CHECK(rd.out.find("TMS time scales") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(d / "dry"));
}

TEST_CASE("tms-fire: mass_scale = \"auto\" takes the largest two-digit S_m whose body inertia fraction meets its target") {
  // The time-scale report's body fraction (L/2R)^2 m*/c_n / t(delta_max) of the scenario's powder and body at S_m.
  auto fraction = [](const tms::Scenario& sc, double S) {
    const double R = sc.sample.particle_radius * sc.sample.radius_scale;
    tms::TimeScaleInput in;
    in.radius = R;
    in.density = sc.material.density;
    in.mass_scale = S;
    in.time_step = 1e-9;
    in.temperature = sc.furnace.hold_temperature;
    in.green_overlap = std::max(2.0 * R * (sc.sample.radius_scale - 1.0) / sc.sample.radius_scale, 1e-3 * R);
    in.body_half_extent = 0.5 * std::min(sc.sample.diameter, sc.sample.height);
    return tms::time_scales(fire::make_law(sc), in).body_inertial_fraction;
  };
  auto resolved = [](std::vector<std::string> sets) {
    fire::Options o;
    o.quiet = true;
    o.sets = std::move(sets);
    return fire::resolve_scenario(o);
  };
  // S is the largest number of two significant digits with fraction(S) <= target (the fraction is linear in S).
  auto largest = [&](const tms::Scenario& sc, double target) {
    const double S = sc.scaling.mass_scale, unit = std::pow(10.0, std::floor(std::log10(S)) - 1.0);
    CHECK(std::abs(S / unit - std::round(S / unit)) < 1e-9);
    CHECK(fraction(sc, S) <= target);
    CHECK(fraction(sc, S + unit) > target);
  };
  // The default scenario (3 um, fired from 25 C): 0.8 at the paper's S_m, below a firing's 1.4: the paper's 1.8e19.
  const tms::Scenario a = resolved({"scaling.mass_scale=auto"});
  CHECK(a.scaling.mass_scale == 1.8e19);
  CHECK(fraction(a, 1.8e19) == tms_test::rel(0.8).epsilon(0.05));
  // The same body started hot (at the hold temperature, above T_min): the whole body sinters at once, target 0.1.
  const tms::Scenario b = resolved({"scaling.mass_scale=auto", "furnace.initial_temperature=1623.15"});
  CHECK(b.scaling.mass_scale < 1.8e19);
  largest(b, tms::body_inertia_threshold);
  // A 9 um body fired from cold: target 1.4.
  const tms::Scenario c = resolved({"scaling.mass_scale=auto", "sample.diameter=9e-6", "sample.height=9e-6"});
  CHECK(c.scaling.mass_scale < 1.8e19);
  largest(c, fire::firing_body_fraction);
  // A number stays what it is.
  CHECK(resolved({"scaling.mass_scale=1e18"}).scaling.mass_scale == 1e18);
}

TEST_CASE("tms-fire: an interrupted run resumes bit-identically") {
  const auto d = tms_test_fire::dir("resume");
  fire::Options o;
  o.scenario_file = tms_test_fire::scenario(d).string();
  o.out_dir = (d / "straight").string();
  REQUIRE(tms_test_fire::run(o).code == fire::exit_ok);
  o.out_dir = (d / "broken").string();
  o.stop_after_steps = 67;  // as if Ctrl-C came at step 67
  const auto r1 = tms_test_fire::run(o);
  CHECK(r1.code == fire::exit_interrupted);
  CHECK(r1.err.find("--resume") != std::string::npos);
  fire::Options again;
  again.resume_dir = (d / "broken").string();
  const auto r2 = tms_test_fire::run(again);
  INFO(r2.err);
  REQUIRE(r2.code == fire::exit_ok);
  for (const char* f : {"series.csv", "profiles.csv", "neck_histogram.csv", "section.csv", "particles.pvd",
                        "particles_000000120.vtu", "checkpoint.bin"})
    CHECK_MESSAGE(tms::read_file(d / "straight" / f) == tms::read_file(d / "broken" / f), f);
  // resume refuses changes
  again.sets = {"furnace.hold_time=2"};
  CHECK(tms_test_fire::run(again).code == fire::exit_usage);
  // a wall-time limit stops the same way (exit 3, the resume hint) and the resumed run ends identically
  o.out_dir = (d / "walled").string();
  o.stop_after_steps = 0;
  o.max_wall_time = 1e-9;  // reached at the first step
  const auto r3 = tms_test_fire::run(o);
  CHECK(r3.code == fire::exit_wall_limit);
  CHECK(r3.err.find("wall-time limit") != std::string::npos);
  CHECK(r3.err.find("--resume") != std::string::npos);
  fire::Options resume_walled;
  resume_walled.resume_dir = (d / "walled").string();
  REQUIRE(tms_test_fire::run(resume_walled).code == fire::exit_ok);
  CHECK(tms::read_file(d / "straight" / "series.csv") == tms::read_file(d / "walled" / "series.csv"));
}

TEST_CASE("tms-fire: bad input is a clear message and a non-zero exit, with no half-written output") {
  const auto d = tms_test_fire::dir("bad");
  const auto sc = tms_test_fire::scenario(d);
  auto with_csv = [&](const std::string& csv) {
    tms::write_file_atomic(d / "lattice.csv", csv);
    fire::Options o;
    o.scenario_file = sc.string();
    o.out_dir = (d / "out").string();
    std::filesystem::remove_all(d / "out");
    return tms_test_fire::run(o);
  };
  auto r = with_csv("x,y,z,radius\n0,0,0,1e-7\n1e-7,0,oops,1e-7\n");
  CHECK(r.code == fire::exit_error);
  CHECK(r.err.find("lattice.csv:3") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(d / "out" / "series.csv"));
  r = with_csv("x,y,z,radius\n0,0,0,1e-7\n2e-7,0,0,-1e-7\n");
  CHECK(r.code == fire::exit_error);
  CHECK(r.err.find(":3") != std::string::npos);
  r = with_csv("x,y,z,radius\n0,0,0,1e-7\n2e-7,0,nan,1e-7\n");
  CHECK(r.code == fire::exit_error);
  r = with_csv("x,y,z,radius\n0,0,0,1e-7\n0,0,0,1e-7\n");
  CHECK(r.code == fire::exit_error);
  CHECK(r.err.find("same position") != std::string::npos);
  std::filesystem::remove(d / "lattice.csv");
  r = with_csv("");
  std::filesystem::remove(d / "lattice.csv");
  {
    fire::Options o;
    o.scenario_file = sc.string();
    o.out_dir = (d / "out").string();
    r = tms_test_fire::run(o);
    CHECK(r.code == fire::exit_error);
    CHECK(r.err.find("lattice.csv") != std::string::npos);
  }
  fire::Options o;
  o.scenario_file = (d / "none.toml").string();
  CHECK(tms_test_fire::run(o).code == fire::exit_usage);
  o.scenario_file.clear();
  o.sets = {"furnace.hold_temprature=1500"};
  r = tms_test_fire::run(o);
  CHECK(r.code == fire::exit_usage);
  CHECK(r.err.find("did you mean furnace.hold_temperature") != std::string::npos);
  o.sets = {"time.time_step=-1"};
  CHECK(tms_test_fire::run(o).code == fire::exit_usage);
  o.sets.clear();
  o.backend = "cuda";
  r = tms_test_fire::run(o);
  CHECK(r.code == fire::exit_usage);
  CHECK(r.err.find("without CUDA") != std::string::npos);
  o.backend = "openmp";
  o.resume_dir = (d / "nothing").string();
  CHECK(tms_test_fire::run(o).code == fire::exit_usage);
}

#if __has_include(<CLI/CLI.hpp>)
TEST_CASE("tms-fire: the command line takes options before and after the scenario, one value per --set") {
  auto parse = [](std::vector<const char*> args, fire::Options& o, std::string& err) {
    std::ostringstream out_s, err_s;
    o.out = &out_s;
    o.err = &err_s;
    args.insert(args.begin(), "tms-fire");
    const int code = fire::parse_command_line(static_cast<int>(args.size()), args.data(), o);
    err = err_s.str();
    return code;
  };
  std::string err;
  fire::Options o;
  CHECK(parse({"--set", "time.end_time=540", "run.toml", "--set", "furnace.hold_temperature=1300", "-o", "out",
               "--backend", "cuda", "--max-wall-time", "590"},
              o, err) == -1);
  CHECK(o.scenario_file == "run.toml");  // not taken for a second value of the --set before it
  CHECK(o.sets == std::vector<std::string>{"time.end_time=540", "furnace.hold_temperature=1300"});
  CHECK(o.out_dir == "out");
  CHECK(o.backend == "cuda");
  CHECK(o.max_wall_time == 590.0);
  fire::Options defaults;
  CHECK(parse({}, defaults, err) == -1);  // no scenario: the built-in default
  CHECK(defaults.scenario_file.empty());
  CHECK(fire::output_dir(defaults) == "fire-out");
  fire::Options bad;
  CHECK(parse({"--max-wall-time", "-5"}, bad, err) == fire::exit_usage);
  CHECK(err.find("--max-wall-time") != std::string::npos);
  fire::Options two;  // two scenario files: a usage error, not a silent choice
  CHECK(parse({"a.toml", "b.toml"}, two, err) == fire::exit_usage);
  fire::Options help;
  CHECK(parse({"--help"}, help, err) == 0);
}
#endif

TEST_CASE("tms-fire: a body of two powders (tms::Materials<2>): the coarse powder is generated, stored and drawn") {
  namespace fs = std::filesystem;
  const fs::path d = tms_test_fire::dir("two-powders");
  tms::write_file_atomic(d / "two.toml",
                         "[sample]\ndiameter = 1.6e-6\nheight = 1.6e-6\npacking_fraction = 0.5\nouter_layer = 'shell'\n"
                         "[powder2]\nvolume_fraction = 0.4\nparticle_radius = 1.5e-7\ndensity = 6050\nyoungs_modulus = 2.1e11\n"
                         "[scaling]\nexperimental_diameter = 5e-3\n[furnace]\nhold_time = 0.1\n[time]\ntime_step = 5e-3\n"
                         "[output]\nseries_interval = 0.05\nvtu_interval = 0.1\ncheckpoint_interval = 0.1\nprobe_count = 3\n"
                         "profile_times = []\nplots = false\n");
  fire::Options o;
  o.scenario_file = (d / "two.toml").string();
  o.out_dir = (d / "out").string();
  o.threads = 2;
  const auto r = tms_test_fire::run(o);
  INFO(r.err);
  REQUIRE(r.code == 0);
  // The last snapshot draws the materials; the checkpoint resumes (the same scenario, two materials).
  std::string last;
  for (const auto& e : fs::directory_iterator(d / "out"))
    if (e.path().extension() == ".vtu" && e.path().filename().string() > last) last = e.path().filename().string();
  std::ifstream in(d / "out" / last);
  std::stringstream text;
  text << in.rdbuf();
  CHECK(text.str().find("Name=\"material\"") != std::string::npos);
  const auto cp = tms::read_checkpoint<fire::State>(d / "out" / "checkpoint.bin");
  std::size_t coarse = 0;
  for (int m : cp.particles.material) coarse += m == 1;
  CHECK(coarse > 0);
  CHECK(coarse < cp.particles.size());
  // A second powder in a read body is refused with the keys to change.
  fire::Options bad = o;
  bad.out_dir = (d / "bad").string();
  bad.sets = {"sample.source=file", "sample.file=x.csv"};
  const auto b = tms_test_fire::run(bad);
  CHECK(b.code == fire::exit_usage);
  CHECK(b.err.find("[powder2] volume_fraction") != std::string::npos);
}

#endif
