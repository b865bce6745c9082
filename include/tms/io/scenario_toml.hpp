// tms/io/scenario_toml.hpp: a Scenario (tms/io/scenario.hpp) read from TOML (toml++), overridden by
// `--set section.key=value` and written back as scenario.resolved.toml. Host only; kept apart from
// scenario.hpp because toml++ does not compile under nvcc.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include <toml++/toml.h>

#include "tms/io/scenario.hpp"

namespace tms {

namespace detail {

inline void assign_node(const std::string& where, const ScenarioField& f, const toml::node& n) {
  const std::string name = field_label(f);
  auto wrong_type = [&](const char* want) {
    std::ostringstream s;
    n.visit([&](auto&& x) { s << x; });
    scenario_fail(where, name + " = " + s.str() + " has the wrong type; expected " + want + " (" + range_text(f) + ")");
  };
  std::visit(
      [&](auto* ref) {
        using T = std::remove_pointer_t<decltype(ref)>;
        if constexpr (std::is_same_v<T, double>) {
          double v;
          if (auto w = n.as_string(); w && f.word && w->get() == f.word) {  // the word that stands for the number
            *ref = 0.0;
            return;
          }
          if (auto d = n.as_floating_point()) v = d->get();
          else if (auto i = n.as_integer()) v = static_cast<double>(i->get());
          else wrong_type("a number");
          check_range(where, f, v, format_number(v));
          *ref = v;
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          std::int64_t v = 0;
          if (auto i = n.as_integer()) v = i->get();
          else if (auto d = n.as_floating_point(); d && std::isfinite(d->get()) && d->get() == std::floor(d->get()) &&
                                                 std::abs(d->get()) < 9e18)
            v = static_cast<std::int64_t>(d->get());
          else wrong_type("an integer");
          check_range(where, f, static_cast<double>(v), std::to_string(v));
          *ref = v;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (auto b = n.as_boolean()) *ref = b->get();
          else wrong_type("true or false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          auto str = n.as_string();
          if (!str) wrong_type("a string in quotes");
          const std::string v = str->get();
          if (f.choices) {
            const std::string c = std::string("|") + f.choices + "|";
            if (v.empty() || c.find("|" + v + "|") == std::string::npos)
              scenario_fail(where, name + " = \"" + v + "\" is not allowed; allowed: " + range_text(f));
          }
          *ref = v;
        } else {
          std::vector<double> out;
          if (auto arr = n.as_array()) {
            for (const auto& e : *arr) {
              double v;
              if (auto d = e.as_floating_point()) v = d->get();
              else if (auto i = e.as_integer()) v = static_cast<double>(i->get());
              else wrong_type("a list of numbers");
              check_range(where, f, v, format_number(v));
              out.push_back(v);
            }
          } else if (auto d = n.as_floating_point()) {
            check_range(where, f, d->get(), format_number(d->get()));
            out.push_back(d->get());
          } else if (auto i = n.as_integer()) {
            out.push_back(static_cast<double>(i->get()));
            check_range(where, f, out.back(), format_number(out.back()));
          } else {
            wrong_type("a list of numbers, e.g. [60, 120]");
          }
          *ref = out;
        }
      },
      f.ref);
}

inline std::string line_of(const toml::node& n) {
  const auto& src = n.source();
  std::string out;  // built by appending (g++ 12 warns falsely on ":" + std::to_string)
  if (src.begin.line) out.append(1, ':').append(std::to_string(src.begin.line));
  return out;
}

}  // namespace detail

namespace detail {
// The [[walls]] array of tables: every wall from the defaults of a ScenarioWall and its keys.
inline std::vector<ScenarioWall> read_walls(const toml::node& node, const std::string& where) {
  const toml::array* arr = node.as_array();
  if (!arr || !arr->is_array_of_tables())
    scenario_fail(where + line_of(node), "walls are [[walls]] tables, one per wall (e.g. [[walls]] shape = \"plane\"), "
                                         "not a [walls] section or a value");
  std::vector<ScenarioWall> walls;
  for (const toml::node& e : *arr) {
    ScenarioWall w;
    const std::string who = " ([[walls]] " + std::to_string(walls.size() + 1) + ")";
    for (auto&& [key_k, value] : *e.as_table()) {
      const std::string key(key_k.str()), at = where + line_of(value) + who;
      bool found = false;
      visit_wall_fields(w, [&](const ScenarioField& f) {
        if (found || key != f.key) return;
        found = true;
        assign_node(at, f, value);
      });
      if (!found) {
        std::string best;
        std::size_t bd = std::numeric_limits<std::size_t>::max();
        visit_wall_fields(w, [&](const ScenarioField& f) {
          if (const std::size_t d = edit_distance(key, f.key); d < bd) bd = d, best = f.key;
        });
        scenario_fail(at, "unknown key '" + key + "' in [[walls]]; did you mean " + best + "?");
      }
    }
    walls.push_back(w);
  }
  return walls;
}
}  // namespace detail

// Applies the keys of a parsed TOML table to `s`; `where` (a file name) prefixes every message.
inline void apply_scenario_table(Scenario& s, const toml::table& root, const std::string& where) {
  const auto sections = scenario_sections();
  for (auto&& [sec_key, sec_node] : root) {
    const std::string sec(sec_key.str());
    const std::string at = where + detail::line_of(sec_node);
    if (sec == "walls") {
      if (where.starts_with("--set"))
        detail::scenario_fail(where, "the [[walls]] tables are given in the scenario file, not with --set");
      s.walls = detail::read_walls(sec_node, where);
      continue;
    }
    if (std::find(sections.begin(), sections.end(), sec) == sections.end()) {
      std::string best;
      std::size_t bd = std::numeric_limits<std::size_t>::max();
      for (const auto& c : sections)
        if (const std::size_t d = detail::edit_distance(sec, c); d < bd) bd = d, best = c;
      if (!sec_node.is_table())
        detail::scenario_fail(at, "unknown top-level key '" + sec + "'; every key belongs to a section such as [" + best +
                                      "] (sections: sample, material, powder2, contact, sintering, heat, scaling, furnace, time, output, and [[walls]] tables)");
      detail::scenario_fail(at, "unknown section [" + sec + "]; did you mean [" + best + "]?");
    }
    const toml::table* tbl = sec_node.as_table();
    if (!tbl) detail::scenario_fail(at, "'" + sec + "' must be a section [" + sec + "], not a value");
    for (auto&& [key_k, node] : *tbl) {
      const std::string key(key_k.str());
      const std::string kat = where + detail::line_of(node);
      bool found = false;
      visit_fields(s, [&](const detail::ScenarioField& f) {
        if (found || sec != f.section || key != f.key) return;
        found = true;
        detail::assign_node(kat, f, node);
      });
      if (!found)
        detail::scenario_fail(kat, "unknown key '" + key + "' in [" + sec + "]; did you mean " +
                                       detail::nearest_key(s, sec, key) + "?");
    }
  }
}

// Reads a scenario file over the defaults (MODEL.md) and checks it. A relative [sample] file is taken
// relative to the scenario file and stored as an absolute path, so that the scenario means the same
// from any working folder (and its resolved copy can be moved).
inline Scenario read_scenario(const std::filesystem::path& path, Scenario base = {}) {
  const std::string where = path.string();
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw ScenarioError(where + ": no such file");
  if (std::filesystem::is_directory(status)) throw ScenarioError(where + ": is a folder, not a scenario file (TOML)");
  if (!std::filesystem::is_regular_file(status))
    throw ScenarioError(where + ": is not a regular file (a device, pipe or socket), not a scenario file (TOML)");
  toml::table root;
  try {
    root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw ScenarioError(where + ":" + std::to_string(e.source().begin.line) + ":" +
                        std::to_string(e.source().begin.column) + ": TOML syntax error: " + std::string(e.description()));
  }
  apply_scenario_table(base, root, where);
  if (base.sample.source == "file" && !base.sample.file.empty() && std::filesystem::path(base.sample.file).is_relative())
    base.sample.file = std::filesystem::absolute(path.parent_path() / base.sample.file).lexically_normal().string();
  validate_scenario(base, where);
  return base;
}

// Reads a scenario from TOML text (a resolved scenario that another process made, tms-fire under mpirun)
// over the defaults and checks it; `where` names it in messages.
inline Scenario parse_scenario(std::string_view text, const std::string& where, Scenario base = {}) {
  toml::table root;
  try {
    root = toml::parse(text, where);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(where + ":" + std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column) +
                        ": TOML syntax error: " + std::string(e.description()));
  }
  apply_scenario_table(base, root, where);
  validate_scenario(base, where);
  return base;
}

// Applies one "section.key=value" override; the value is TOML (a bare word is taken as a string).
inline void apply_override(Scenario& s, std::string_view assignment) {
  const std::string where = "--set " + std::string(assignment);
  const std::size_t eq = assignment.find('=');
  const std::size_t dot = assignment.find('.');
  if (eq == std::string_view::npos || dot == std::string_view::npos || dot > eq)
    throw ScenarioError(where + ": expected section.key=value, e.g. --set furnace.hold_temperature=1523.15");
  auto trim = [](std::string_view v) {
    while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
    while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
    return std::string(v);
  };
  const std::string sec = trim(assignment.substr(0, dot)), key = trim(assignment.substr(dot + 1, eq - dot - 1));
  const std::string value = trim(assignment.substr(eq + 1));
  toml::table t;
  try {
    t = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    t = toml::table{};
    t.insert("v", value);  // a bare word: a string
  }
  toml::table sect;
  sect.insert(key, *t.get("v"));
  toml::table root;
  root.insert(sec, sect);
  apply_scenario_table(s, root, where);
}

// The scenario as TOML, every key, with unit and doc comments: rereading it gives the same scenario.
inline std::string scenario_to_toml(const Scenario& sc) {
  Scenario s = sc;
  std::ostringstream out;
  out << "# tms-fire scenario, every key resolved (SI units). Rerun with: tms-fire scenario.resolved.toml\n";
  auto key_line = [&](const detail::ScenarioField& f) {
    const std::string value = detail::format_value(f, [](const std::string& v) {
      std::ostringstream q;
      q << toml::value<std::string>(v);  // TOML quoting and escapes
      return q.str();
    });
    std::string line = std::string(f.key) + " = " + value;
    if (line.size() < 40) line.resize(40, ' ');
    out << line << " # " << (*f.unit ? std::string("[") + f.unit + "] " : std::string()) << f.doc << "\n";
  };
  std::string current;
  visit_fields(s, [&](const detail::ScenarioField& f) {
    if (current != f.section) {
      out << "\n[" << f.section << "]\n";
      current = f.section;
    }
    key_line(f);
  });
  for (ScenarioWall& w : s.walls) {  // each wall, every key
    out << "\n[[walls]]\n";
    visit_wall_fields(w, key_line);
  }
  return out.str();
}

}  // namespace tms
