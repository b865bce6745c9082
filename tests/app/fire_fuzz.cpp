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
// generated ~100-particle cylinder (--dry-run, which checks what the run checks). The runs stop at
// COUNT or when BUDGET_S seconds are spent; the output says how many ran.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include <tms/io/scenario.hpp>

#include "process.hpp"

namespace {

using namespace fire_test;

int failures = 0;

struct Key {
  std::string section, name, kind;  // kind: double, int, bool, string, list
  double lo, hi;
  bool lo_open, hi_open;
  std::string choices;  // "a|b"
};

std::vector<Key> keys() {
  std::vector<Key> out;
  tms::Scenario s;
  tms::visit_fields(s, [&](const tms::detail::ScenarioField& f) {
    Key k{f.section, f.key, "", f.min, f.max, f.min_open, f.max_open, f.choices ? f.choices : ""};
    k.kind = std::holds_alternative<double*>(f.ref)          ? "double"
             : std::holds_alternative<std::int64_t*>(f.ref)  ? "int"
             : std::holds_alternative<bool*>(f.ref)          ? "bool"
             : std::holds_alternative<std::string*>(f.ref)   ? "string"
                                                              : "list";
    out.push_back(k);
  });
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
  if (k.kind == "list") v.insert(v.end(), {"[]", "[0.05, 0.1]", "[-1]", "[nan]", "[1e300]", "[0.0125]"});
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

void check(const std::string& label, const Ended& e, const fs::path& out, bool dry) {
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
  const std::vector<Key> all = keys();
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
    const int mutations = csv_case ? 0 : 1 + static_cast<int>(r.below(3));
    for (int m = 0; m < mutations; ++m) {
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
    if (r.below(20) == 0) base.lines.push_back(r.below(2) ? "[furnaces]" : "colour = \"red\"");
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
    check(label, e, dir / "out", dry);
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
