// fire_folder.hpp: the output folder's policy. A run never writes over another run's outputs by
// accident:
//   - a new run (--out DIR) needs DIR new or empty;
//   - --overwrite lets it replace an earlier run in DIR: it removes exactly that run's own files (the
//     names tms-fire writes, below) and keeps every other file; a non-empty folder that holds no
//     tms-fire run is refused even then;
//   - --resume DIR continues the run in DIR.
// check() decides before the set-up (and is all a dry run does); prepare() acts only once the set-up
// has passed every check, so that a run that fails at once leaves the earlier outputs as they were.
// While a run writes, it holds an advisory lock (flock) on DIR: a second tms-fire on the same folder is
// refused. Temporaries "<file>.tmp.<pid>" that a killed run left are removed when their process has
// ended (tms/io/atomic_file.hpp).
#pragma once

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <tms/io/atomic_file.hpp>
#include <tms/io/scenario.hpp>

#include "fire_state.hpp"

namespace fire {

inline constexpr const char* resolved_file = "scenario.resolved.toml";
inline constexpr const char* checkpoint_file = "checkpoint.bin";
inline constexpr const char* pvd_file = "particles.pvd";
inline constexpr const char* resolved_first_line = "# tms-fire scenario";

// A snapshot's file name: particles_<step, 9 digits>.<extension>.
inline std::string snapshot_name(std::size_t step, const char* extension) {
  char name[64];
  std::snprintf(name, sizeof name, "particles_%09zu.%s", step, extension);
  return name;
}

// The walls' snapshot beside particles_<step>.vtu (a run with walls).
inline std::string wall_snapshot_name(std::size_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "walls_%09zu.vtp", step);
  return name;
}

// Whether `name` is a file a tms-fire run writes: scenario.resolved.toml, the tables, the checkpoint,
// the PVD index, snapshots particles_<digits>.vtu/.csv/.pvtu (and the pieces particles_<digits>_<digits>.vtu
// of a run under mpirun) and walls_<digits>.vtp, and the plots (fig<digits>_<words>.png,
// necks.png) of scripts/plot_fire.py.
inline bool is_run_file(const std::string& name) {
  const RunState state;
  std::vector<std::string> fixed{resolved_file, checkpoint_file, pvd_file, "necks.png", state.defects.file()};
  for (const Table* t : state.tables()) fixed.emplace_back(t->file());
  if (std::find(fixed.begin(), fixed.end(), name) != fixed.end()) return true;
  const std::string_view n = name;
  auto words = [](std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == '_'; });
  };
  auto digits = [](std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (n.starts_with("particles_") && (n.ends_with(".vtu") || n.ends_with(".csv")))  // a piece: particles_<step>_<rank>.vtu
    return digits(n.substr(10, n.size() - 14)) ||
           (n.ends_with(".vtu") && n.size() > 19 && digits(n.substr(10, 9)) && n[19] == '_' && digits(n.substr(20, n.size() - 24)));
  if (n.starts_with("particles_") && n.ends_with(".pvtu")) return digits(n.substr(10, n.size() - 15));
  if (n.starts_with("walls_") && n.ends_with(".vtp")) return digits(n.substr(6, n.size() - 10));
  if (n.starts_with("fig") && n.ends_with(".png")) {
    const std::string_view mid = n.substr(3, n.size() - 7);
    const std::size_t k = mid.find('_');
    return k != std::string_view::npos && digits(mid.substr(0, k)) && words(mid.substr(k + 1));
  }
  return false;
}

class OutputFolder {
 public:
  enum class Mode { fresh, overwrite, resume };

  // Decides whether a run may write to `dir` (nothing is written); throws tms::ScenarioError naming the
  // folder, what it holds and what to do.
  static OutputFolder check(const std::filesystem::path& dir, Mode mode) {
    OutputFolder f(dir, mode);
    f.check_policy();
    return f;
  }

  OutputFolder(OutputFolder&& o) noexcept : dir_(std::move(o.dir_)), mode_(o.mode_), lock_(std::exchange(o.lock_, -1)) {}
  OutputFolder& operator=(OutputFolder&&) = delete;
  ~OutputFolder() {
    if (lock_ >= 0) ::close(lock_);  // releases the lock
  }

  const std::filesystem::path& path() const { return dir_; }

  // Makes the folder ready: creates it, locks it, checks again under the lock, removes an earlier run's
  // files (--overwrite) and stale temporaries. Returns what it did, for the report ("" if nothing).
  std::string prepare() {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) throw std::runtime_error("cannot create the output folder " + dir_.string() + ": " + ec.message());
    lock_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (lock_ < 0) throw std::runtime_error("cannot open the output folder " + dir_.string() + ": " + std::strerror(errno));
    if (::flock(lock_, LOCK_EX | LOCK_NB) != 0)
      throw tms::ScenarioError(dir_.string() + ": another tms-fire is writing to this folder now; wait for it, or choose "
                               "another --out");
    check_policy();  // again: another run may have written here since check()
    std::size_t removed = 0, kept = 0;
    std::string example;
    if (mode_ == Mode::overwrite)
      for (const auto& e : entries()) {
        std::error_code rm;
        if (is_run_file(e.filename().string()) && std::filesystem::is_regular_file(e, rm) && std::filesystem::remove(e, rm))
          ++removed;
        else if (!is_temporary(e.filename().string()))
          ++kept, example = example.empty() ? e.filename().string() : example;
      }
    const auto stale = tms::remove_stale_temporaries(dir_, [](const std::string& target) {
      return is_run_file(std::filesystem::path(target).filename().string());
    });
    std::string report;
    if (removed) report += "removed the " + std::to_string(removed) + " files of the earlier run in " + dir_.string();
    if (kept)
      report += std::string(report.empty() ? "" : "; ") + "kept " + std::to_string(kept) + " files tms-fire did not write (e.g. " +
                example + ")";
    if (!stale.empty())
      report += std::string(report.empty() ? "" : "; ") + "removed " + std::to_string(stale.size()) +
                " temporaries that a killed run left";
    return report;
  }

 private:
  OutputFolder(std::filesystem::path dir, Mode mode) : dir_(std::move(dir)), mode_(mode) {}

  static bool is_temporary(const std::string& name) {
    std::string target;
    long pid = 0;
    return tms::parse_temporary_name(name, target, pid) && is_run_file(target);
  }

  std::vector<std::filesystem::path> entries() const {
    std::vector<std::filesystem::path> out;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) out.push_back(it->path());
    std::sort(out.begin(), out.end());
    return out;
  }

  // Whether the folder holds a tms-fire run: a scenario.resolved.toml that tms-fire wrote, or only files
  // with the names a run writes.
  bool holds_a_run(const std::vector<std::filesystem::path>& files) const {
    std::ifstream in(dir_ / resolved_file);
    std::string first;
    if (in && std::getline(in, first) && first.rfind(resolved_first_line, 0) == 0) return true;
    return std::all_of(files.begin(), files.end(), [](const std::filesystem::path& e) {
      const std::string n = e.filename().string();
      return is_run_file(n) || is_temporary(n);
    });
  }

  void check_policy() const {
    const std::string d = dir_.string();
    std::error_code ec;
    const auto status = std::filesystem::status(dir_, ec);
    if (mode_ == Mode::resume) {
      if (!std::filesystem::is_directory(status)) throw tms::ScenarioError("--resume " + d + ": no such folder");
      if (!std::filesystem::exists(dir_ / checkpoint_file))
        throw tms::ScenarioError("--resume " + d + ": no " + checkpoint_file + " (the run stopped before its first checkpoint); "
                                 "start it again with: tms-fire " + (dir_ / resolved_file).string() + " --out " + d + " --overwrite");
      return;
    }
    if (!std::filesystem::exists(status)) return;
    if (!std::filesystem::is_directory(status)) throw tms::ScenarioError("--out " + d + ": exists and is not a folder");
    const auto files = entries();
    if (files.empty()) return;
    std::string listed;
    for (std::size_t k = 0; k < files.size() && k < 3; ++k) listed += (k ? ", " : "") + files[k].filename().string();
    if (files.size() > 3) listed += ", ... (" + std::to_string(files.size()) + " entries)";
    const bool run = holds_a_run(files);
    if (mode_ == Mode::overwrite && !run)
      throw tms::ScenarioError("--out " + d + " holds files that no tms-fire run wrote (" + listed + "); --overwrite replaces only "
                               "an earlier run's outputs: choose a new or empty folder");
    if (mode_ == Mode::fresh)
      throw tms::ScenarioError("--out " + d + " is not empty (" + listed + ")" +
                               (run ? "; it holds a tms-fire run: continue it with `tms-fire --resume " + d +
                                          "`, replace its outputs with --overwrite, or choose another --out"
                                    : "; choose a new or empty folder"));
  }

  std::filesystem::path dir_;
  Mode mode_;
  int lock_ = -1;
};

}  // namespace fire
