// Drives the atlas binary as users and batch systems do, for the sweep and
// fault tests: spawn it (or `mpirun … atlas`), signal it, wait for it, and
// look at what it left in its result directory. Builds on run_atlas.h, the
// command-line tests' runner.
#ifndef ATLAS_TESTS_ATLAS_SWEEP_HARNESS_H_
#define ATLAS_TESTS_ATLAS_SWEEP_HARNESS_H_

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "files/owned_files.h"
#include "tests/atlas/run_atlas.h"

namespace atlas::testing {

// Starts the binary (or `mpirun … binary`) with `args`; stderr goes to
// `log`. Returns the child's pid. With `pending_sigterm` the binary starts
// with a SIGTERM already pending (blocked and raised before the exec, which
// keeps both): the signal of its very first instant.
inline pid_t Spawn(const std::vector<std::string>& args, const fs::path& log, bool mpi = false,
                   const std::vector<std::string>& environment = {}, bool pending_sigterm = false) {
  std::vector<std::string> argv;
  if (mpi) argv = {"mpirun", "--oversubscribe", "-np", "2"};
  argv.push_back(ATLAS_BINARY);
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* err = std::fopen(log.c_str(), "w");
    if (err) ::dup2(::fileno(err), STDERR_FILENO);
    if (mpi) {
      ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
      ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    }
    for (const std::string& assignment : environment) {
      const std::size_t equals = assignment.find('=');
      ::setenv(assignment.substr(0, equals).c_str(), assignment.substr(equals + 1).c_str(), 1);
    }
    if (pending_sigterm) {
      sigset_t term;
      sigemptyset(&term);
      sigaddset(&term, SIGTERM);
      ::sigprocmask(SIG_BLOCK, &term, nullptr);
      ::kill(::getpid(), SIGTERM);
    }
    std::vector<char*> c_argv;
    for (std::string& a : argv) c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    ::execvp(c_argv[0], c_argv.data());
    ::_exit(127);
  }
  return pid;
}

// The exit status, or 128 + the signal that ended the process.
inline int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

// Runs the binary with `args` to its end, its stderr in Scratch()/NAME.log;
// returns the exit status (run_atlas.h's RunAtlas takes shell text instead).
inline int RunLogged(const std::vector<std::string>& args, const std::string& name,
                     bool mpi = false) {
  return Wait(Spawn(args, Scratch() / (name + ".log"), mpi));
}

// Results `a` and `b` hold the same atlas.nc data (their run attributes —
// host, command line, times — aside), judged by xarray
// (tools/check_atlas_nc.py --same).
inline void ExpectSameNetcdfData(const fs::path& a, const fs::path& b) {
  const std::string command = "/usr/bin/python3 " + std::string(ATLAS_SOURCE_DIR) +
                              "/tools/check_atlas_nc.py --same " + a.string() + " " + b.string() +
                              " >/dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

// How many finished tiles DIR/tiles holds.
inline int TileFiles(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir / "tiles", ec)) {
    if (entry.path().extension() == ".bin") ++n;
  }
  return n;
}

// Waits until `out` holds at least `tiles` tiles (or a minute passed).
inline void WaitForTiles(const fs::path& out, int tiles) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (TileFiles(out) < tiles && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// Waits until process `pid` catches SIGTERM (its handler is installed: the
// dynamic loader has done its work and the run has begun), or has exited.
inline void WaitForStopHandler(pid_t pid) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  const std::string status_path = "/proc/" + std::to_string(pid) + "/status";
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream status(status_path);
    std::string line;
    bool alive = false;
    while (std::getline(status, line)) {
      if (line.rfind("State:", 0) == 0) alive = line.find('Z') == std::string::npos;
      if (line.rfind("SigCgt:", 0) == 0) {
        const unsigned long long caught = std::stoull(line.substr(7), nullptr, 16);
        if (caught & (1ull << (SIGTERM - 1))) return;
      }
    }
    if (!alive) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// Waits until process `pid` holds SIGTERM blocked (atlas's main has begun)
// or catches it; false if it did neither within a minute or exited first.
inline bool WaitForStopSignalsHeld(pid_t pid) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  const std::string status_path = "/proc/" + std::to_string(pid) + "/status";
  const unsigned long long term = 1ull << (SIGTERM - 1);
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream status(status_path);
    std::string line;
    bool alive = false, held = false;
    while (std::getline(status, line)) {
      if (line.rfind("State:", 0) == 0) alive = line.find('Z') == std::string::npos;
      if (line.rfind("SigBlk:", 0) == 0 || line.rfind("SigCgt:", 0) == 0) {
        held = held || (std::stoull(line.substr(7), nullptr, 16) & term) != 0;
      }
    }
    if (!alive) return false;
    if (held) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

// The files a killed run may leave behind: its temporaries, by the one rule
// every writer names them with (files/owned_files.h).
inline std::vector<std::string> Temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (IsTemporaryName(entry.path().filename().string())) found.push_back(entry.path().string());
  }
  return found;
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_ATLAS_SWEEP_HARNESS_H_
