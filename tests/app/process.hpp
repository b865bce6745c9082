// process.hpp: the helpers of the tms-fire process tests (fire_kill.cpp, fire_fuzz.cpp): run tms-fire
// as a child process (posix_spawn, from a driver that starts no threads, so that no fork happens after
// OpenMP threads exist), wait for it with a time limit, signal it; read and compare output folders; a
// seeded random stream that gives the same numbers on every platform.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace fire_test {

namespace fs = std::filesystem;

inline std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

// A child process with its stdout and stderr in files.
struct Child {
  pid_t pid = -1;
  fs::path out, err;
  std::chrono::steady_clock::time_point start;
};

inline Child spawn(const std::vector<std::string>& args, const fs::path& log_stem) {
  Child c;
  c.out = log_stem.string() + ".out";
  c.err = log_stem.string() + ".err";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  c.start = std::chrono::steady_clock::now();
  const int rc = posix_spawn(&c.pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0]);
  return c;
}

struct Ended {
  int code = -1;         // exit code, or -1
  int signal = 0;        // the signal that ended it, or 0
  bool timed_out = false;
  double seconds = 0;
  std::string out, err;
};

// Waits for the child, at most `limit` seconds (then SIGKILL and timed_out).
inline Ended wait(Child& c, double limit) {
  Ended e;
  int status = 0;
  for (;;) {
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count() > limit) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &status, 0);
      e.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
  if (WIFEXITED(status)) e.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  e.out = read(c.out);
  e.err = read(c.err);
  return e;
}

inline Ended run(const std::vector<std::string>& args, const fs::path& log_stem, double limit) {
  Child c = spawn(args, log_stem);
  return wait(c, limit);
}

// Every regular file of a folder: name -> bytes.
inline std::map<std::string, std::string> files_of(const fs::path& d) {
  std::map<std::string, std::string> m;
  if (!fs::exists(d)) return m;
  for (const auto& e : fs::directory_iterator(d))
    if (e.is_regular_file()) m[e.path().filename().string()] = read(e.path());
  return m;
}

// The temporaries ("*.tmp.<pid>") in a folder.
inline std::vector<std::string> temporaries(const fs::path& d) {
  std::vector<std::string> t;
  if (!fs::exists(d)) return t;
  for (const auto& e : fs::directory_iterator(d))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) t.push_back(e.path().filename().string());
  return t;
}

// splitmix64: the same stream for a seed on every platform (std:: distributions are not portable).
struct Random {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * static_cast<double>(n)); }
};

// A cylinder of a simple cubic lattice (spacing 1.97e-7 m, radius 1.015e-7 m: 1.5 % overlap) as CSV.
inline std::string lattice_csv(int half_width, int layers, double radius_in_cells) {
  std::string s = "x,y,z,radius\n";
  const double a = 1.97e-7;
  char line[128];
  for (int i = -half_width; i <= half_width; ++i)
    for (int j = -half_width; j <= half_width; ++j)
      for (int k = 0; k < layers; ++k)
        if (i * i + j * j <= radius_in_cells * radius_in_cells) {
          std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,1.015e-7\n", i * a, j * a, k * a);
          s += line;
        }
  return s;
}

}  // namespace fire_test
