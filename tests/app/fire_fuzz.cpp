// fire_fuzz: tms-fire on random mutations of a valid scenario and of a valid particle CSV. Every run
// must end, within a time limit, with exit code 0, 1 or 2, say why when it is not 0 (a "tms-fire: ..."
// line), write no non-finite number (nan, inf) in any file and leave no temporary. Real runs get
// --max-wall-time 5 (a mutated end time may ask for hours), so for them exit 3 at that limit is an end too.
//
//   tms_fire_fuzz TMS_FIRE WORK_DIR [SEED] [COUNT] [BUDGET_S]
//
// Seeded (splitmix64): the same seed gives the same mutations. The key list and each key's bounds come
// from tms::visit_fields, so every key is mutated at and beyond its own bounds, to wrong types, left out
// and given twice. Two bases: a 27-particle lattice read from a CSV (real runs of a few steps) and a
// generated ~100-particle cylinder (--dry-run, which checks what the run checks). Half the cases carry
// [[walls]] (a substrate, a die with a floor and a punch, or a moving plate); their keys (from
// tms::visit_wall_fields) are mutated the same way, and the tables themselves: an unknown key, an empty
// table, a [walls] section, a motion against a punch's keys, a wall through the body, a third material.
// A wall case refused as bad input (exit 2) must name the file and the wall (or the file's line), and no
// wall may reach the library's own checks (tms::WallSet's messages number the walls from 0 and name no
// file). The runs stop at COUNT or when BUDGET_S seconds are spent; the output says how many ran.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include <tms/io/scenario.hpp>
#include <tms/io/scenario_walls.hpp>

#include "process.hpp"

namespace {

using namespace fire_test;

int failures = 0;

struct Key {
  std::string section, name, kind;  // kind: double, int, bool, string, list
  double lo, hi;
  bool lo_open, hi_open;
  std::string choices;  // "a|b"
  std::string word;     // a word that stands for a number ("hold", "rigid")
};

Key key_of(const tms::detail::ScenarioField& f) {
  Key k{f.section, f.key, "", f.min, f.max, f.min_open, f.max_open, f.choices ? f.choices : "", f.word ? f.word : ""};
  k.kind = std::holds_alternative<double*>(f.ref)          ? "double"
           : std::holds_alternative<std::int64_t*>(f.ref)  ? "int"
           : std::holds_alternative<bool*>(f.ref)          ? "bool"
           : std::holds_alternative<std::string*>(f.ref)   ? "string"
                                                            : "list";
  return k;
}

// The sections' keys, or (walls = true) the keys of one [[walls]] table.
std::vector<Key> keys(bool walls = false) {
  std::vector<Key> out;
  tms::Scenario s;
  tms::ScenarioWall w;
  auto add = [&](const tms::detail::ScenarioField& f) { out.push_back(key_of(f)); };
  if (walls) tms::visit_wall_fields(w, add);
  else tms::visit_fields(s, add);
  return out;
}

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  std::string s = b;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// A value for a key: at a bound, just beyond it, extreme, of the wrong type, or in range.
std::string value_for(const Key& k, Random& r) {
  std::vector<std::string> v = {"\"abc\"", "true", "[1, 2]", "{ a = 1 }", "nan", "inf", "-inf", "0", "-1", "1e300", "-1e300",
                                "1e-300", "9223372036854775807", "1.5"};
  if (std::isfinite(k.lo)) {
    v.push_back(number(k.lo));
    v.push_back(number(k.lo - std::max(1e-12, std::abs(k.lo) * 1e-9)));
    v.push_back(number(k.lo == 0 ? 1e-300 : k.lo * (1 + 1e-9)));
  }
  if (std::isfinite(k.hi)) {
    v.push_back(number(k.hi));
    v.push_back(number(k.hi + std::max(1e-12, std::abs(k.hi) * 1e-9)));
    v.push_back(number(k.hi * (1 - 1e-9)));
  }
  if (std::isfinite(k.lo) && std::isfinite(k.hi) && k.hi > k.lo) {  // in range, log-uniform where it spans decades
    const double u = r.uniform();
    v.push_back(number(k.lo > 0 && k.hi / k.lo > 100 ? k.lo * std::pow(k.hi / k.lo, u) : k.lo + u * (k.hi - k.lo)));
  }
  if (k.kind == "int") v.insert(v.end(), {"3", "1000000000000", "-5"});
  if (k.kind == "bool") v.insert(v.end(), {"false", "1"});
  if (k.kind == "string") {
    v.insert(v.end(), {"\"\"", "\"file\"", "\"generate\"", "\"shell\"", "\"paper\"", "\"constant\"", "\"/dev/zero\"", "\"/tmp\""});
    if (k.name == "file") v.insert(v.end(), {"\"particles.csv\"", "\"missing.csv\""});
  }
  for (std::size_t a = 0; !k.choices.empty() && a != std::string::npos;) {  // each allowed word, and one of another key
    const std::size_t b = k.choices.find('|', a);
    v.push_back("\"" + k.choices.substr(a, b == std::string::npos ? b : b - a) + "\"");
    a = b == std::string::npos ? b : b + 1;
  }
  if (!k.word.empty()) v.insert(v.end(), {"\"" + k.word + "\"", k.word == "hold" ? "\"rigid\"" : "\"hold\""});
  if (k.kind == "list") v.insert(v.end(), {"[]", "[0.05, 0.1]", "[-1]", "[nan]", "[1e300]", "[0.0125]"});
  if (k.kind == "list" && k.section == "walls")  // a point, a direction or a velocity: three numbers
    v.insert(v.end(), {"[0, 0, 0]", "[0, 0]", "[0, 0, 1, 0]", "[0, 0, -1]", "[1, 0, 0]", "[nan, 0, 1]", "[0, inf, 0]", "[1e-300, 0, 0]",
                       "[0, 0, 1e-6]", "[0, 0, -1e-8]", "[0, 0, 2e-7]", "[\"a\", 0, 0]", "[1, 1, 1]", "[0, 0, 10]"});
  if (k.section == "walls" && k.kind == "double")  // the lattice's and the cylinder's lengths
    v.insert(v.end(), {"1e-7", "3e-7", "1e-6", "-1e-7", "2e-12"});
  return v[r.below(v.size())];
}

struct Base {
  const char* name;
  std::vector<std::string> lines;  // "[section]" or "key = value"
  bool dry_run;
};

// The 27-particle lattice (3 x 3 x 3): 20 steps with every output.
Base file_base() {
  return {"file",
          {"[sample]", "source = \"file\"", "file = \"particles.csv\"", "outer_layer = \"shell\"", "[scaling]",
           "experimental_diameter = 5e-3", "[furnace]", "initial_temperature = 1400.0", "hold_temperature = 1623.15",
           "hold_time = 0.1", "[time]", "time_step = 5e-3", "[output]", "series_interval = 0.01", "profile_times = [0.05]",
           "vtu_interval = 0.05", "csv_interval = 10", "checkpoint_interval = 0.05", "probe_count = 3", "histogram_bins = 5",
           "plots = false"},
          false};
}

// A generated cylinder of about 100 particles, dry run.
Base generated_base() {
  return {"generate",
          {"[sample]", "diameter = 1e-6", "height = 1e-6", "packing_fraction = 0.55", "outer_layer = \"shell\"", "[scaling]",
           "experimental_diameter = 10e-3", "[time]", "time_step = 1e-2", "end_time = 0.1", "[output]", "series_interval = 0.05",
           "vtu_interval = 0.05", "checkpoint_interval = 0.05", "probe_count = 3", "profile_times = [0.05]", "plots = false"},
          true};
}

// The walls a base may carry, [[walls]] tables that fit both bodies (the lattice: centres at z = 0 to
// 3.94e-7 m and |x|, |y| <= 1.97e-7 m, R = 1.015e-7 m; the cylinder: 1 um wide and high, from z = 0 up).
const std::vector<std::vector<std::string>> wall_sets = {
    {"[[walls]]", "shape = \"plane\"", "place = \"touching\"", "thermal = \"isothermal\"", "temperature = \"hold\"",
     "conductivity = 7.0", "sinters = true"},
    {"[[walls]]", "shape = \"cylinder\"", "place = \"touching\"", "youngs_modulus = \"rigid\"", "friction = 0.3", "[[walls]]",
     "shape = \"plane\"", "place = \"touching\"", "youngs_modulus = \"rigid\"", "friction = 0.3", "[[walls]]", "shape = \"disc\"",
     "point = [0, 0, 2e-6]", "normal = [0, 0, -1]", "radius = 1e-6", "place = \"touching\"", "motion = \"pressure\"",
     "pressure = 1e6", "approach_speed = 1e-8", "mass = 100.0", "youngs_modulus = \"rigid\"", "friction = 0.3"},
    {"[[walls]]", "shape = \"rectangle\"", "point = [0, 0, 2e-6]", "normal = [0, 0, -1]", "axis = [1, 0, 0]", "length = 1e-6",
     "width = 1e-6", "place = \"touching\"", "motion = \"velocity\"", "velocity = [0, 0, -1e-9]"},
};

// The lines [begin, end) of the k-th [[walls]] table's keys.
std::pair<std::size_t, std::size_t> wall_block(const std::vector<std::string>& lines, std::size_t k) {
  std::size_t seen = 0, begin = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].front() != '[') continue;
    if (begin < lines.size()) return {begin, i};
    if (lines[i] == "[[walls]]" && seen++ == k) begin = i + 1;
  }
  return {begin, lines.size()};
}

std::size_t wall_count(const std::vector<std::string>& lines) {
  return static_cast<std::size_t>(std::count(lines.begin(), lines.end(), "[[walls]]"));
}

// Sets `name` in the k-th wall's table (replacing its line, or adding one), or (value empty) leaves it out.
void set_wall_line(std::vector<std::string>& lines, std::size_t k, const std::string& name, const std::string& value, bool twice) {
  const auto [begin, end] = wall_block(lines, k);
  const std::string line = name + " = " + value;
  for (std::size_t i = begin; i < end; ++i)
    if (lines[i].rfind(name + " =", 0) == 0) {
      if (value.empty()) lines.erase(lines.begin() + static_cast<long>(i));
      else lines[i] = line;
      if (twice && !value.empty()) lines.insert(lines.begin() + static_cast<long>(i), line);
      return;
    }
  if (value.empty()) return;
  lines.insert(lines.begin() + static_cast<long>(end), line);
  if (twice) lines.insert(lines.begin() + static_cast<long>(end), line);
}

// One mutation of the walls' tables (not of a key's value): returns what it did, for the label.
std::string mutate_walls(std::vector<std::string>& lines, Random& r) {
  const std::size_t n = wall_count(lines), k = r.below(n);
  switch (r.below(8)) {
    case 0: set_wall_line(lines, k, r.below(2) ? "fricton" : "colour", "0.2", false); return "an unknown wall key";
    case 1: lines.push_back("[[walls]]"); return "an empty [[walls]] table";
    case 2: {  // a section, or a value, where the tables belong
      if (r.below(2)) {
        lines[wall_block(lines, 0).first - 1] = "[walls]";
        return "[walls] as a section";
      }
      lines.insert(lines.begin(), "walls = 1");
      return "walls as a value";
    }
    case 3: {  // a motion with another motion's keys
      static const char* motions[] = {"\"fixed\"", "\"velocity\"", "\"pressure\""};
      static const char* keys[][2] = {{"pressure", "1e6"}, {"velocity", "[0, 0, -1e-9]"}, {"mass", "1.0"}, {"area", "1e-12"}, {"approach_speed", "1e-9"}};
      const char* m = motions[r.below(3)];
      const auto* kv = keys[r.below(std::size(keys))];
      set_wall_line(lines, k, "motion", m, false);
      set_wall_line(lines, k, kv[0], kv[1], false);
      return std::string("motion = ") + m + " with " + kv[0] + " = " + kv[1];
    }
    case 4: {  // a plane through the body, or all of it behind
      static const char* points[] = {"[0, 0, 2e-7]", "[0, 0, 1]", "[0, 0, 1.015e-7]"};
      const char* p = points[r.below(3)];
      set_wall_line(lines, k, "shape", "\"plane\"", false);
      set_wall_line(lines, k, "place", "\"given\"", false);
      set_wall_line(lines, k, "point", p, false);
      return std::string("a plane at point = ") + p;
    }
    case 5: {  // materials: a third one, or every wall a material of its own
      for (std::size_t j = 0; j < n; ++j) set_wall_line(lines, j, "friction", std::to_string(0.1 * static_cast<double>(j + 1)), false);
      lines.insert(lines.end(), {"[[walls]]", "shape = \"plane\"", "point = [0, 0, -1e-6]", "friction = 0.05"});
      return "a material per wall";
    }
    case 6: {  // a pin or a die that does not fit the body
      set_wall_line(lines, k, "shape", "\"cylinder\"", false);
      set_wall_line(lines, k, "side", r.below(2) ? "\"outside\"" : "\"inside\"", false);
      const bool touching = r.below(2) == 0;
      set_wall_line(lines, k, "place", touching ? "\"touching\"" : "\"given\"", false);
      if (!touching) set_wall_line(lines, k, "radius", r.below(2) ? "1e-7" : "1e-5", false);
      return "a cylinder about the body's axis";
    }
    default: {  // a fast wall
      set_wall_line(lines, k, "motion", "\"velocity\"", false);
      set_wall_line(lines, k, "velocity", r.below(2) ? "[0, 0, 10]" : "[0, 0, 1e-5]", false);
      return "a fast wall";
    }
  }
}

// Sets `key` in the section's block (replacing the base's line, or adding one).
void set_line(std::vector<std::string>& lines, const Key& k, const std::string& value, bool twice) {
  const std::string head = "[" + k.section + "]", line = k.name + " = " + value;
  std::size_t at = lines.size();
  bool in = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].front() == '[') in = lines[i] == head;
    if (in && lines[i].rfind(k.name + " =", 0) == 0) {
      lines[i] = line;
      if (twice) lines.insert(lines.begin() + static_cast<long>(i) + 1, line);
      return;
    }
    if (lines[i] == head) at = i + 1;
  }
  if (at == lines.size()) lines.push_back(head), at = lines.size();
  lines.insert(lines.begin() + static_cast<long>(at), line);
  if (twice) lines.insert(lines.begin() + static_cast<long>(at), line);
}

// The mutated CSV: a field replaced, a line dropped, doubled, nearly doubled or cut, a column added.
std::string mutate_csv(const std::string& csv, Random& r) {
  std::vector<std::string> lines;
  for (std::size_t p = 0; p < csv.size();) {
    const std::size_t e = csv.find('\n', p);
    lines.push_back(csv.substr(p, e - p));
    p = e + 1;
  }
  const std::size_t i = 1 + r.below(lines.size() - 1);
  static const char* fields[] = {"nan", "inf", "-1", "0", "1e300", "-1e300", "abc", "", "1e-300", "1e6", " 3e-7 ", "0x10"};
  switch (r.below(10)) {
    case 0: {  // one field
      std::string& l = lines[i];
      const std::size_t c = r.below(4);
      std::size_t a = 0;
      for (std::size_t k = 0; k < c; ++k) a = l.find(',', a) + 1;
      const std::size_t b = l.find(',', a);
      l = l.substr(0, a) + fields[r.below(std::size(fields))] + (b == std::string::npos ? "" : l.substr(b));
      break;
    }
    case 1: lines.erase(lines.begin() + static_cast<long>(i)); break;
    case 2: lines.insert(lines.begin() + static_cast<long>(i), lines[i]); break;  // an exact duplicate
    case 3: lines.push_back(lines[i].substr(0, lines[i].rfind(',')) + ",1.0150000001e-7"); break;  // near duplicate
    case 4: lines[i] = lines[i].substr(0, lines[i].rfind(',')); break;  // a field short
    case 5: {  // an optional column, every value extreme or ordinary
      static const char* cols[] = {"temperature", "vx", "wz", "flags", "material"};
      static const char* vals[] = {"1e300", "-1", "0", "300", "1e-300", "7", "nan"};
      const char* col = cols[r.below(std::size(cols))];
      const char* val = vals[r.below(std::size(vals))];
      lines[0] += std::string(",") + col;
      for (std::size_t k = 1; k < lines.size(); ++k) lines[k] += std::string(",") + (k == i ? val : std::string(col) == "temperature" ? "300" : "0");
      break;
    }
    case 6: lines[0] = r.below(2) ? "x,y,z" : "x,y,z,radius,radius"; break;
    case 7: lines.push_back(r.below(2) ? "1e300,0,0,1e-7" : "1e3,0,0,1e-7"); break;  // a particle far away
    case 8: lines.resize(1 + r.below(2)); break;  // header only, or one particle
    default: lines[i] = "\x01\xff\xfe garbage"; break;
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// Whether a text holds "nan" or "inf" as a word (any case).
bool non_finite_word(const std::string& text) {
  std::string w;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const char c = i < text.size() ? static_cast<char>(std::tolower(static_cast<unsigned char>(text[i]))) : ' ';
    if (std::isalpha(static_cast<unsigned char>(c))) {
      w += c;
      continue;
    }
    if (w == "nan" || w == "inf" || w == "infinity") return true;
    w.clear();
  }
  return false;
}

// named: a case whose every mutation was of its [[walls]] tables in the file, so that a refusal (exit 2)
// must name the file and the wall.
void check(const std::string& label, const Ended& e, const fs::path& out, bool dry, bool named = false) {
  auto bad = [&](const std::string& why) {
    std::printf("FAIL %s: %s (exit %d, signal %d, %.2f s)\n  stderr: %s\n", label.c_str(), why.c_str(), e.code, e.signal, e.seconds,
                e.err.substr(0, 600).c_str());
    ++failures;
  };
  if (e.timed_out) return bad("no end within the time limit");
  const bool walled = e.code == 3 && !dry && e.err.find("stopped at the wall-time limit") != std::string::npos;  // --max-wall-time 5
  if ((e.code < 0 || e.code > 2) && !walled) return bad("exit code outside 0, 1, 2");
  if (e.code != 0 && e.err.find("tms-fire: ") == std::string::npos && e.err.find("Error") == std::string::npos)
    bad("a non-zero exit without a message");
  if (e.err.find("tms::WallSet") != std::string::npos || e.err.find("tms::WallSystem") != std::string::npos)
    bad("a wall refused by the library's own check (its wall numbered from 0, no file): tms-fire's checks should refuse it first");
  if (named && e.code == 2 && (e.err.find("s.toml:") == std::string::npos || e.err.find("TOML syntax error") == std::string::npos) &&
      (e.err.find("s.toml") == std::string::npos || e.err.find("walls") == std::string::npos))
    bad("a refused wall whose message names neither the file and the wall nor the file's line");
  if (dry && fs::exists(out)) bad("a dry run wrote " + out.string());
  for (const auto& [name, text] : files_of(out))
    if (!name.ends_with(".bin") && non_finite_word(text)) bad(name + " holds a non-finite number");
  for (const auto& t : temporaries(out)) bad("temporary " + t + " left");
  if (e.code == 0 && !dry && !fs::exists(out / "series.csv")) bad("exit 0 without series.csv");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: tms_fire_fuzz TMS_FIRE WORK_DIR [SEED] [COUNT] [BUDGET_S]\n");
    return 2;
  }
  const std::string fire = argv[1];
  const fs::path work = fs::absolute(argv[2]);
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 18;
  const int count = argc > 4 ? std::atoi(argv[4]) : 200;
  const double budget = argc > 5 ? std::atof(argv[5]) : 90;
  const double limit = 30;  // [s] for one run
  Random r{seed};
  fs::remove_all(work);
  fs::create_directories(work / "logs");
  const std::string csv = lattice_csv(1, 3, 1.5);  // 3 x 3 x 3
  const std::vector<Key> all = keys(), wall_keys = keys(true);
  const auto t0 = std::chrono::steady_clock::now();
  int ran = 0, by_code[4] = {0, 0, 0, 0};
  for (int n = 0; n < count; ++n) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > budget) break;
    const fs::path dir = work / ("case" + std::to_string(n));
    fs::create_directories(dir);
    const bool csv_case = r.below(4) == 0;
    Base base = csv_case || r.below(2) ? file_base() : generated_base();
    write(dir / "particles.csv", csv_case ? mutate_csv(csv, r) : csv);
    std::vector<std::string> args{fire, (dir / "s.toml").string(), "--out", (dir / "out").string(), "-q", "-j", "1"};
    std::string label = "case " + std::to_string(n) + " (seed " + std::to_string(seed) + ", " + base.name + " base";
    if (csv_case) label += ", mutated CSV";
    const bool walled = r.below(2) == 0;
    if (walled) {
      const auto& w = wall_sets[r.below(wall_sets.size())];
      base.lines.insert(base.lines.end(), w.begin(), w.end());
      label += ", " + std::to_string(wall_count(base.lines)) + " wall(s)";
    }
    const int mutations = csv_case ? 0 : 1 + static_cast<int>(r.below(3));
    bool named = walled && mutations > 0;  // every mutation in the walls' tables of the file
    for (int m = 0; m < mutations; ++m) {
      if (walled && r.below(2) == 0 && wall_count(base.lines) > 0) {  // a wall's key, or the tables
        const std::size_t how = r.below(8), w = r.below(wall_count(base.lines));
        const Key& k = wall_keys[r.below(wall_keys.size())];
        const std::string at = "walls[" + std::to_string(w + 1) + "]." + k.name;
        if (how == 0) {
          set_wall_line(base.lines, w, k.name, "", false);
          label += ", no " + at;
        } else if (how == 1) {
          set_wall_line(base.lines, w, k.name, value_for(k, r), true);
          label += ", " + at + " twice";
        } else if (how == 2) {
          const std::string v = value_for(k, r);
          args.insert(args.end(), {"--set", "walls." + k.name + "=" + v});
          label += ", --set walls." + k.name + "=" + v;
          named = false;
        } else if (how == 3) {
          label += ", " + mutate_walls(base.lines, r);
        } else {
          const std::string v = value_for(k, r);
          set_wall_line(base.lines, w, k.name, v, false);
          label += ", " + at + " = " + v;
        }
        continue;
      }
      named = false;
      const Key& k = all[r.below(all.size())];
      const std::size_t how = r.below(10);
      if (how == 0) {  // left out
        std::erase_if(base.lines, [&](const std::string& l) { return l.rfind(k.name + " =", 0) == 0; });
        label += ", no " + k.section + "." + k.name;
      } else if (how == 1) {  // given twice
        const std::string v = value_for(k, r);
        set_line(base.lines, k, v, true);
        label += ", " + k.section + "." + k.name + " twice";
      } else if (how == 2) {  // as --set
        const std::string v = value_for(k, r);
        args.push_back("--set");
        args.push_back(k.section + "." + k.name + "=" + v);
        label += ", --set " + k.section + "." + k.name + "=" + v;
      } else {
        const std::string v = value_for(k, r);
        set_line(base.lines, k, v, false);
        label += ", " + k.section + "." + k.name + " = " + v;
      }
    }
    if (r.below(20) == 0) {
      base.lines.push_back(r.below(2) ? "[furnaces]" : "colour = \"red\"");
      label += ", " + base.lines.back();
      named = false;
    }
    label += ")";
    std::string toml;
    for (const auto& l : base.lines) toml += l + "\n";
    write(dir / "s.toml", toml);
    // a real run only of a read sample (a few steps, and --max-wall-time against a mutated end time); a
    // generated one, where a mutation may ask for millions of particles, is a dry run (it generates up
    // to 20,000, estimates more)
    const bool read = std::count(base.lines.begin(), base.lines.end(), "source = \"file\"") == 1 &&
                      std::none_of(args.begin(), args.end(), [](const std::string& a) { return a.rfind("sample.source=", 0) == 0; });
    const bool dry = base.dry_run || !read;
    if (dry) args.push_back("--dry-run");
    else args.insert(args.end(), {"--max-wall-time", "5"});
    const Ended e = run(args, work / "logs" / std::to_string(n), limit);
    check(label, e, dir / "out", dry, named);
    ++ran;
    if (e.code >= 0 && e.code <= 3) ++by_code[e.code];
    if (!failures) fs::remove_all(dir);  // keep the cases only when something failed
  }
  const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%d runs in %.1f s (seed %llu): exit 0: %d, exit 1: %d, exit 2: %d, exit 3: %d; %d failure(s)\n", ran, spent,
              static_cast<unsigned long long>(seed), by_code[0], by_code[1], by_code[2], by_code[3], failures);
  if (ran < count) std::printf("(stopped at the %.0f s budget before %d runs)\n", budget, count);
  return failures ? 1 : 0;
}
