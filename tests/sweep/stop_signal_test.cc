#include "sweep/engine/stop_signal.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

namespace atlas {
namespace {

using Clock = std::chrono::steady_clock;

struct ChildResult {
  int status;
  std::string err;
  double seconds;
};

// Runs `body` in a forked child with the stop handlers installed and its
// stderr captured; the handlers' effects (an exit at once) cannot be
// watched in-process.
template <typename Body>
ChildResult InChild(Body body) {
  int pipe_fds[2];
  EXPECT_EQ(::pipe(pipe_fds), 0);
  const Clock::time_point start = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], STDERR_FILENO);
    ::close(pipe_fds[0]);
    InstallStopHandlers();
    SetStopMessage("atlas: stopped; resume me");
    ::_exit(body());
  }
  ::close(pipe_fds[1]);
  std::string err;
  char buffer[256];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) err.append(buffer, n);
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), err, seconds};
}

void SleepSeconds(double seconds) {
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

TEST(StopSignal, OutsideTheTilesASignalExits75AtOnceWithTheMessage) {
  for (int signal : {SIGTERM, SIGINT, SIGUSR1}) {
    const ChildResult r = InChild([signal] {
      ::raise(signal);
      return 0;  // not reached: the handler exits
    });
    EXPECT_EQ(r.status, kExitResumable) << signal;
    EXPECT_EQ(r.err, "atlas: stopped; resume me\n") << signal;
  }
}

TEST(StopSignal, DuringTheTilesTheFirstSignalIsOnlyRecorded) {
  const ChildResult r = InChild([] {
    StopModeScope finishing(StopMode::kFinishInFlight, 30);
    if (StopRequested()) return 1;
    ::raise(SIGTERM);
    return StopRequested() ? 0 : 2;  // the tile in flight may finish
  });
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
}

TEST(StopSignal, TilesInFlightGetTheGracePeriodAndNoMore) {
  const ChildResult r = InChild([] {
    StopModeScope finishing(StopMode::kFinishInFlight, 1);  // 1 s of grace
    ::raise(SIGTERM);
    SleepSeconds(30);  // a tile that would take far longer
    return 0;
  });
  EXPECT_EQ(r.status, kExitResumable);
  EXPECT_EQ(r.err, "atlas: stopped; resume me\n");
  EXPECT_GE(r.seconds, 0.9);   // the grace period (alarm(1): at least 1 s less scheduling slack)
  EXPECT_LT(r.seconds, 10.0);  // not the 30 s of the tile
}

TEST(StopSignal, ARepeatWithinASecondIsTheSameEventALaterOneStopsAtOnce) {
  const ChildResult r = InChild([] {
    StopModeScope finishing(StopMode::kFinishInFlight, 60);
    ::raise(SIGTERM);
    ::raise(SIGTERM);  // the same event delivered twice (batch system and shell)
    if (!StopRequested()) return 1;
    SleepSeconds(1.2);  // beyond the 1 s window
    ::raise(SIGINT);    // a deliberate second signal
    return 2;           // not reached
  });
  EXPECT_EQ(r.status, kExitResumable);
  EXPECT_GE(r.seconds, 1.2);
  EXPECT_LT(r.seconds, 30.0);  // far from the 60 s of grace
}

TEST(StopSignal, LeavingTheTilesRestoresExitAtOnce) {
  const ChildResult r = InChild([] {
    { StopModeScope finishing(StopMode::kFinishInFlight, 60); }
    ::raise(SIGTERM);
    return 0;
  });
  EXPECT_EQ(r.status, kExitResumable);
}

}  // namespace
}  // namespace atlas
