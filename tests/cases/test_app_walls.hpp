// tms-fire with [[walls]] (issue 19), end to end on its output files: a body sintering on a substrate
// (the plate's force against the body's momentum, the base held while the top shrinks, a plate that
// neither sinters nor rubs leaving the free firing as it was), heat from an isothermal plate against
// the body's heat content, hot pressing in a die (the punch's travel and load against its stated
// dynamics, its pressure against the target, faster densification than the free firing), the walls'
// snapshots in the PVD, and --resume with walls to the same bits. Also the walls that do not fit the
// body, refused with the file, the wall, the key and the allowed value, and a read body's material
// column (one powder, with walls as without). In process, on the ~250-particle
// lattice of test_app_fire.hpp (a few hundred steps per run); tms-fire's fuzzing of [[walls]] runs the
// binary (tests/app/fire_fuzz.cpp).
#pragma once

#if !defined(__CUDACC__) && !defined(THRUST_DEVICE_SYSTEM) && __has_include(<toml++/toml.h>)

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "support/approx.hpp"
#include "test_app_fire.hpp"

namespace tms_test_fire_walls {

namespace fs = std::filesystem;
using tms_test_fire::contains;

// The lattice of test_app_fire.hpp: 259 particles of R = 1.015e-7 m, centres at z = 0 to 6 x 1.97e-7 m,
// |x|, |y| <= 3.6 x 1.97e-7 m. `furnace`: lines of its [furnace] besides hold_time; `sections`: more
// sections. Series every step, so that sums over the rows are sums over the steps.
inline std::string scenario_text(const std::string& furnace, double end_time, const std::string& walls, const std::string& sections = "") {
  return "[sample]\nsource = 'file'\nfile = 'lattice.csv'\nouter_layer = 'shell'\n"
         "[scaling]\nexperimental_diameter = 5e-3\n" +
         sections + "[furnace]\n" + furnace + "hold_time = " + tms::detail::format_number(end_time) +
         "\n[time]\ntime_step = 5e-3\n"
         "[output]\nseries_interval = 5e-3\nprofile_times = []\nvtu_interval = 1.0\ncsv_interval = 0\n"
         "checkpoint_interval = 1.0\nprobe_count = 3\nplots = false\n" +
         walls;
}

// Writes the lattice and the scenario into d, runs it into d/out_name; the run must succeed.
inline fs::path fire_into(const fs::path& d, const std::string& name, const std::string& text, std::vector<std::string> sets = {}) {
  tms::write_file_atomic(d / "lattice.csv", tms_test_fire::lattice_csv());
  tms::write_file_atomic(d / (name + ".toml"), text);
  const auto r = tms_test_fire::run(tms_test_fire::options(d / (name + ".toml"), d / name, std::move(sets)));
  INFO(name, ": ", r.err);
  REQUIRE(r.code == fire::exit_ok);
  return d / name;
}

// A CSV table as columns of numbers; every cell must be a finite number.
struct Table {
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> columns;
  std::size_t rows = 0;

  const std::vector<double>& operator[](const std::string& name) const {
    const auto it = columns.find(name);
    if (it == columns.end()) FAIL("no column " << name);
    return it->second;
  }
};

inline Table read_table(const fs::path& file) {
  Table t;
  std::istringstream in(tms::read_file(file));
  std::string line, cell;
  std::getline(in, line);
  for (std::istringstream h(line); std::getline(h, cell, ',');) t.names.push_back(cell);
  while (std::getline(in, line)) {
    std::istringstream r(line);
    for (const std::string& name : t.names) {
      REQUIRE(std::getline(r, cell, ','));
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      INFO(file.filename().string(), " row ", t.rows + 1, " column ", name, " = '", cell, "'");
      REQUIRE((end != cell.c_str() && *end == '\0' && std::isfinite(v)));
      t.columns[name].push_back(v);
    }
    ++t.rows;
  }
  return t;
}

// The numbers of a VTK XML DataArray's text (the first with Name="name" after `from`).
inline std::vector<double> data_array(const std::string& xml, const std::string& name, std::size_t from = 0) {
  const std::size_t tag = xml.find("Name=\"" + name + "\"", from);
  REQUIRE_MESSAGE(tag != std::string::npos, "no DataArray " << name);
  const std::size_t begin = xml.find('>', tag) + 1, end = xml.find("</DataArray>", begin);
  std::vector<double> out;
  std::istringstream s(xml.substr(begin, end - begin));
  for (double v; s >> v;) out.push_back(v);
  return out;
}

inline long xml_count(const std::string& xml, const std::string& attribute) {
  const std::size_t at = xml.find(attribute + "=\"");
  REQUIRE_MESSAGE(at != std::string::npos, "no " << attribute);
  return std::strtol(xml.c_str() + at + attribute.size() + 2, nullptr, 10);
}

// One walls_<step>.vtp: well formed (every polygon's corners among its points, one cell per polygon
// in every cell array) and drawing `walls` walls; returns its points, three numbers each.
inline std::vector<double> check_vtp(const fs::path& file, int walls) {
  INFO(file.filename().string());
  const std::string xml = tms::read_file(file);
  REQUIRE(xml.rfind("<?xml", 0) == 0);
  CHECK(contains(xml, "<VTKFile type=\"PolyData\""));
  CHECK(contains(xml, "</VTKFile>"));
  const long points = xml_count(xml, "NumberOfPoints"), polys = xml_count(xml, "NumberOfPolys");
  const std::vector<double> xyz = data_array(xml, "points");
  CHECK(static_cast<long>(xyz.size()) == 3 * points);
  const std::vector<double> connectivity = data_array(xml, "connectivity"), offsets = data_array(xml, "offsets");
  REQUIRE(static_cast<long>(offsets.size()) == polys);
  CHECK(offsets.back() == static_cast<double>(connectivity.size()));
  for (double c : connectivity) CHECK((c >= 0 && c < static_cast<double>(points)));
  const std::vector<double> wall = data_array(xml, "wall");
  CHECK(static_cast<long>(wall.size()) == polys);
  CHECK(wall.back() == walls - 1);
  for (const char* name : {"load", "pressure", "heat_flow", "isothermal", "temperature"})
    CHECK_MESSAGE(static_cast<long>(data_array(xml, name).size()) == polys, name);
  CHECK(static_cast<long>(data_array(xml, "force").size()) == 3 * polys);
  for (double v : xyz) CHECK(std::isfinite(v));
  return xyz;
}

// The PVD lists each particles_<step>.vtu (part 0) with a walls_<step>.vtp (part 1) of the same time,
// every listed file exists; returns the listed walls files.
inline std::vector<std::string> check_pvd(const fs::path& out) {
  const std::string pvd = tms::read_file(out / "particles.pvd");
  std::vector<std::string> vtp;
  std::size_t vtu = 0;
  std::string last_time;
  for (std::size_t at = pvd.find("<DataSet"); at != std::string::npos; at = pvd.find("<DataSet", at + 1)) {
    const std::string entry = pvd.substr(at, pvd.find("/>", at) - at);
    auto attribute = [&](const char* a) {
      const std::size_t b = entry.find(std::string(a) + "=\"") + std::string(a).size() + 2;
      return entry.substr(b, entry.find('"', b) - b);
    };
    const std::string file = attribute("file"), part = attribute("part"), time = attribute("timestep");
    CHECK_MESSAGE(fs::exists(out / file), file);
    if (file.ends_with(".vtu")) {
      CHECK(part == "0");
      CHECK(file.rfind("particles_", 0) == 0);
      ++vtu, last_time = time;
    } else {
      CHECK(part == "1");
      CHECK(file == "walls_" + file.substr(6, 9) + ".vtp");
      CHECK(time == last_time);  // beside the particles of the same time
      vtp.push_back(file);
    }
  }
  CHECK(vtu > 1);
  CHECK(vtp.size() == vtu);
  return vtp;
}

// A wall's five columns and the end layers' four exist in series.csv (read_table: all finite).
inline void check_wall_columns(const Table& t, int walls) {
  for (const char* c : {"bottom_diameter_m", "top_diameter_m", "bottom_radial_shrinkage", "top_radial_shrinkage"})
    CHECK_MESSAGE(t.columns.count(c) == 1, c);
  for (int w = 1; w <= walls; ++w)
    for (const char* q : {"force_z_N", "load_N", "pressure_Pa", "travel_m", "heat_flow_W"})
      CHECK_MESSAGE(t.columns.count("wall" + std::to_string(w) + "_" + q) == 1, w, q);
  CHECK(t.columns.count("wall" + std::to_string(walls + 1) + "_force_z_N") == 0);
  CHECK(t.names.size() == 20 + 4 + 5 * static_cast<std::size_t>(walls));
}

inline constexpr const char* substrate =
    "[[walls]]\nshape = 'plane'\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nplace = 'touching'\nthermal = 'isothermal'\n"
    "temperature = 'hold'\nconductivity = 7.0\n";

}  // namespace tms_test_fire_walls

TEST_CASE("tms-fire with walls: a body sintering to a substrate: the plate's force is the body's momentum, its base shrinks less") {
  using namespace tms_test_fire_walls;
  const auto d = tms_test_fire::dir("walls-substrate");
  // isothermal at 1623 K from the start (furnace, body and plate), so that only the plate's mechanics
  // tell the base from the top; 3 s = 600 steps
  const std::string hot = "initial_temperature = 1623.15\n";
  const fs::path glued = fire_into(d, "glued", scenario_text(hot, 3.0, std::string(substrate) + "sinters = true\n"),
                                   {"output.csv_interval=600"});
  const Table t = read_table(glued / "series.csv");
  check_wall_columns(t, 1);
  REQUIRE(t.rows == 601);
  // placed touching: the plane moved onto the lowest particles (z = 0), 1 % of R0 into them
  const tms::Scenario sc = tms::read_scenario(glued / "scenario.resolved.toml");
  const double R = 1.015e-7, R0 = R / sc.sample.radius_scale;  // the particles' radius, and before its scaling
  for (const std::string& f : check_pvd(glued)) {
    const std::vector<double> xyz = check_vtp(glued / f, 1);
    for (std::size_t k = 2; k < xyz.size(); k += 3) CHECK(xyz[k] == tms_test::rel(-R + 0.01 * R0).epsilon(1e-8));
  }
  // No gravity: the plate is the only outside force, so the body's momentum is minus the impulse it
  // took, sum over the steps of dt F_z (the force on the plate). The implicit sintering dashpots, taken
  // against the neighbours' velocities of the step before, conserve momentum to about 1 % here.
  double impulse = 0;
  for (std::size_t n = 1; n < t.rows; ++n) impulse += 5e-3 * t["wall1_force_z_N"][n];
  const tms::ParticleSet end = tms::io::read_particle_csv(glued / "particles_000000600.csv");
  tms::Vec3 momentum;
  for (std::size_t i = 0; i < end.size(); ++i)
    momentum += sc.scaling.mass_scale * sc.material.density * tms::sphere_volume(end.radius[i]) * end.velocity[i];
  CHECK(impulse > 0);  // the sintering contacts pull the plate up, the body down
  CHECK(momentum.z == tms_test::rel(-impulse).epsilon(0.02));
  CHECK(std::abs(momentum.x) < 1e-6 * impulse);
  CHECK(std::abs(momentum.y) < 1e-6 * impulse);
  // the base, sintered to the plate, shrinks less than the top; the plate holds the body's height
  const double bottom = t["bottom_radial_shrinkage"].back(), top = t["top_radial_shrinkage"].back();
  CHECK(top > 0.005);
  CHECK(bottom < 0.9 * top);
  for (double q : t["wall1_heat_flow_W"]) CHECK(q == 0.0);  // plate and body at one temperature

  // A plate the powder neither sinters to nor rubs on: the body shrinks off it at once, and the firing is
  // the free one, column for column (the base as the top).
  const fs::path slid = fire_into(d, "slid", scenario_text(hot, 3.0, std::string(substrate) + "sinters = false\nfriction = 0.0\n"));
  const fs::path free = fire_into(d, "free", scenario_text(hot, 3.0, ""));
  const Table s = read_table(slid / "series.csv"), f = read_table(free / "series.csv");
  REQUIRE(s.rows == f.rows);
  for (const std::string& name : f.names)
    for (std::size_t n = 0; n < f.rows; ++n)
      if (s[name][n] != f[name][n]) CHECK_MESSAGE(s[name][n] == tms_test::rel(f[name][n]).epsilon(1e-12), name, " row ", n);
  for (double F : s["wall1_force_z_N"]) CHECK(F == 0.0);
  CHECK(s["bottom_radial_shrinkage"].back() == tms_test::rel(s["top_radial_shrinkage"].back()).epsilon(1e-6));
  CHECK(bottom < 0.9 * s["bottom_radial_shrinkage"].back());
}

TEST_CASE("tms-fire with walls: the heat an isothermal substrate gives is the body's heat content") {
  using namespace tms_test_fire_walls;
  const auto d = tms_test_fire::dir("walls-heat");
  // constant properties and no radiation or convection: the 1623 K plate is the body's only heat source
  const fs::path out = fire_into(
      d, "heat",
      scenario_text("initial_temperature = 1400.0\n", 2.0, std::string(substrate) + "sinters = true\n",
                    "[material]\nproperties = 'constant'\n[heat]\nemissivity = 0.0\nconvection_coefficient = 0.0\n"));
  const Table t = read_table(out / "series.csv");
  check_wall_columns(t, 1);
  const tms::Scenario sc = tms::read_scenario(out / "scenario.resolved.toml");
  const double C = 259 * sc.material.density * tms::sphere_volume(1.015e-7) * sc.material.heat_capacity;  // [J/K]
  double given = 0;  // [J] into the body: minus the plate's heat flow, summed over the steps
  for (std::size_t n = 1; n < t.rows; ++n) {
    CHECK(t["wall1_heat_flow_W"][n] < 0);
    CHECK(t["mean_K"][n] > t["mean_K"][n - 1]);
    given -= 5e-3 * t["wall1_heat_flow_W"][n];
  }
  CHECK(t["mean_K"].back() > 1420);
  CHECK(C * (t["mean_K"].back() - t["mean_K"].front()) == tms_test::rel(given).epsilon(1e-6));
  CHECK(check_vtp(out / "walls_000000400.vtp", 1).size() == 12);  // one square
}

TEST_CASE("tms-fire with walls: hot pressing in a die: the punch follows its dynamics to its pressure, the body densifies faster, "
          "and --resume gives the same bits") {
  using namespace tms_test_fire_walls;
  const auto d = tms_test_fire::dir("walls-hotpress");
  const double P = 30e6, A = 2e-12, v0 = 1e-7, M = 500, dt = 5e-3;
  const std::string die =
      "[[walls]]\nshape = 'cylinder'\npoint = [0, 0, -1e-6]\nnormal = [0, 0, 1]\nplace = 'touching'\nyoungs_modulus = 'rigid'\n"
      "friction = 0.3\n"
      "[[walls]]\nshape = 'plane'\nplace = 'touching'\nyoungs_modulus = 'rigid'\nfriction = 0.3\n"
      "[[walls]]\nshape = 'disc'\npoint = [0, 0, 2e-6]\nnormal = [0, 0, -1]\nradius = 1.5e-6\nplace = 'touching'\n"
      "motion = 'pressure'\npressure = 30e6\narea = 2e-12\napproach_speed = 1e-7\nmass = 500.0\nyoungs_modulus = 'rigid'\n"
      "friction = 0.3\n";
  const std::string hot = "initial_temperature = 1523.15\nhold_temperature = 1523.15\n";
  const fs::path pressed = fire_into(d, "pressed", scenario_text(hot, 4.0, die));
  const Table t = read_table(pressed / "series.csv");
  check_wall_columns(t, 3);
  REQUIRE(t.rows == 801);
  // The punch's travel s and load L against its dynamics, step by step:
  //   v_{n+1} = (M v_n + dt (P A - L_{n+1})) / (M + c dt),  c = P A / v_0,  v_n = (s_n - s_{n-1}) / dt
  const std::vector<double>&s = t["wall3_travel_m"], &L = t["wall3_load_N"], &p = t["wall3_pressure_Pa"];
  const double c = P * A / v0;
  double v = 0;
  for (std::size_t n = 1; n < t.rows; ++n) {
    const double next = (s[n] - s[n - 1]) / dt;
    CHECK(std::abs(next - (M * v + dt * (P * A - L[n])) / (M + c * dt)) < 1e-6 * v0);
    if (p[n] != L[n] / A) CHECK(p[n] == tms_test::rel(L[n] / A).epsilon(1e-9));
    v = next;
  }
  // ... to its pressure: once the punch only follows the creeping body at u = ds/dt, it holds
  // P (1 - u / v_0) (its dashpot takes the rest), within a few % of the target
  for (std::size_t n = t.rows / 2; n < t.rows; ++n) {
    const double u = (s[n] - s[n - 1]) / dt;
    CHECK(std::abs(p[n] - P * (1 - u / v0)) < 0.01 * P);
    CHECK(p[n] > 0.95 * P);
    CHECK(p[n] < P);
  }
  CHECK(s.back() > 1e-8);
  for (int w = 1; w <= 3; ++w)
    for (double q : t["wall" + std::to_string(w) + "_heat_flow_W"]) CHECK(q == 0.0);  // adiabatic walls
  // the pressed body densifies faster than the free one (the same body, furnace and steps, no walls)
  const Table f = read_table(fire_into(d, "free", scenario_text(hot, 4.0, "")) / "series.csv");
  CHECK(t["relative_density_bulk"].back() > f["relative_density_bulk"].back() + 1e-3);
  CHECK(t["axial_shrinkage"].back() > 2 * f["axial_shrinkage"].back());
  // the walls in ParaView: each snapshot's three walls; the punch drawn where its travel took it
  const std::vector<std::string> vtp = check_pvd(pressed);
  REQUIRE(vtp.size() == 5);
  const std::vector<double> first = check_vtp(pressed / vtp.front(), 3), last = check_vtp(pressed / vtp.back(), 3);
  REQUIRE(first.size() == last.size());
  const std::size_t disc = first.size() - 3 * 64;  // the punch: the last wall, a 64-gon
  for (std::size_t k = disc + 2; k < first.size(); k += 3) CHECK(last[k] == tms_test::rel(first[k] - s.back()).epsilon(1e-8));
  for (std::size_t k = disc; k < first.size(); k += 3) CHECK(last[k] == first[k]);  // translated along z only

  // --resume: stopped at step 333 (between checkpoints), resumed, every file as the straight run's (before
  // the fix the resumed run's PVD listed the walls as part 0, over the particles)
  auto o = tms_test_fire::options(d / "pressed.toml", d / "broken");
  o.stop_after_steps = 333;
  REQUIRE(tms_test_fire::run(o).code == fire::exit_interrupted);
  fire::Options resume;
  resume.resume_dir = (d / "broken").string();
  const auto r = tms_test_fire::run(resume);
  INFO(r.err);
  REQUIRE(r.code == fire::exit_ok);
  const auto a = tms_test_fire::files_of(pressed), b = tms_test_fire::files_of(d / "broken");
  CHECK(a.size() == b.size());
  for (const auto& [name, bytes] : a) {
    const auto it = b.find(name);
    CHECK_MESSAGE(it != b.end(), name);
    if (it != b.end()) CHECK_MESSAGE(it->second == bytes, name, " differs from the straight run");
  }
}

TEST_CASE("tms-fire with walls: walls that do not fit the body are refused with the file, the wall, the key and the allowed value") {
  using namespace tms_test_fire_walls;
  const auto d = tms_test_fire::dir("walls-bad");
  tms::write_file_atomic(d / "lattice.csv", tms_test_fire::lattice_csv());
  struct Case {
    const char* walls;
    std::vector<const char*> message;
  };
  const std::vector<Case> cases = {
      // before the fix: radius = -0.000000 from the library, the wall numbered from 0, no file
      {"[[walls]]\nshape = 'cylinder'\nside = 'outside'\nplace = 'touching'\n",
       {"[[walls]] 1 (cylinder): place = \"touching\" with side = \"outside\"", "the body surrounds its axis", "no radius > 0 fits"}},
      // before the fix these ran to the end (exit 0): a plane through the body, the body behind a plane,
      // a die around a third of it, a plate sweeping through it in one step, a punch tunnelling through it
      {"[[walls]]\nshape = 'plane'\npoint = [0, 0, 2e-7]\n",
       {"[[walls]] 1 (plane): 74 of the 259 particles start with their centres on or behind it", "move point or normal"}},
      {"[[walls]]\nshape = 'plane'\npoint = [0, 0, -1.015e-7]\n[[walls]]\nshape = 'plane'\npoint = [0, 0, 1]\n",
       {"[[walls]] 2 (plane): 259 of the 259 particles", "1 m beyond it"}},
      {"[[walls]]\nshape = 'cylinder'\nradius = 4e-7\n", {"[[walls]] 1 (cylinder):", "on or outside its surface", "radius or side"}},
      {"[[walls]]\nshape = 'plane'\nplace = 'touching'\nmotion = 'velocity'\nvelocity = [0, 0, 10]\n",
       {"[[walls]] 1 (plane): velocity = [0.0, 0.0, 10.0] m/s moves the wall 0.05 m in a step of 0.005 s",
        "allowed: |velocity| <= 1.015e-06 m/s at this time step"}},
      {"[[walls]]\nshape = 'disc'\npoint = [0, 0, 2e-6]\nnormal = [0, 0, -1]\nradius = 1e-6\nplace = 'touching'\n"
       "motion = 'pressure'\npressure = 1e6\napproach_speed = 1e-5\n",
       {"[[walls]] 1 (disc): approach_speed = 1e-05 m/s", "allowed: approach_speed <= 1.015e-06 m/s"}},
  };
  for (const Case& c : cases) {
    tms::write_file_atomic(d / "bad.toml", scenario_text("", 0.1, c.walls));
    for (const bool dry : {true, false}) {
      auto o = tms_test_fire::options(d / "bad.toml", d / "out");
      o.dry_run = dry;
      const auto r = tms_test_fire::run(o);
      INFO(c.walls, dry ? " (dry run)" : "", ": ", r.err);
      CHECK(r.code == fire::exit_usage);
      CHECK(contains(r.err, (d / "bad.toml").string() + ": [[walls]]"));
      for (const char* m : c.message) CHECK(contains(r.err, m));
      CHECK_FALSE(fs::exists(d / "out"));
    }
  }
  // the same walls, fitted: placed touching, or slower, run
  tms::write_file_atomic(d / "good.toml", scenario_text("", 0.1,
                                                        "[[walls]]\nshape = 'plane'\nplace = 'touching'\nmotion = 'velocity'\n"
                                                        "velocity = [0, 0, 1e-6]\n[[walls]]\nshape = 'cylinder'\nplace = 'touching'\n"));
  const auto r = tms_test_fire::run(tms_test_fire::options(d / "good.toml", d / "good"));
  INFO(r.err);
  CHECK(r.code == fire::exit_ok);
}

TEST_CASE("tms-fire: a read body is of one powder: its material column is 0, with walls as without") {
  using namespace tms_test_fire_walls;
  const auto d = tms_test_fire::dir("walls-material");
  // material 1 with walls: a second powder (its [powder2] keys unused), before the fix run without a
  // word; without walls the library's message named neither the file nor the column
  std::string csv = tms_test_fire::lattice_csv();
  csv.replace(csv.find('\n'), 1, ",material\n");
  for (std::size_t at = csv.find('\n') + 1, n = 0; at < csv.size(); at = csv.find('\n', at) + 1, ++n)
    csv.insert(csv.find('\n', at), n == 4 ? ",1" : ",0");
  tms::write_file_atomic(d / "two.csv", csv);
  for (const char* walls : {substrate, ""}) {
    tms::write_file_atomic(d / "two.toml", scenario_text("", 0.1, walls));
    const auto r = tms_test_fire::run(tms_test_fire::options(d / "two.toml", d / "out", {"sample.file=two.csv"}));
    INFO(r.err);
    CHECK(r.code == fire::exit_error);
    CHECK(contains(r.err, (d / "two.csv").string() + ": particle 5 of the file has material 1; a read body is of one powder: allowed: 0"));
    CHECK_FALSE(fs::exists(d / "out"));
  }
}

#endif
