#include "sweep/engine/stop_signal.h"

#include <pthread.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <ctime>

namespace atlas {
namespace {

// Everything the handlers touch is lock-free and set outside them; they call
// only async-signal-safe functions (write, strlen, alarm, _exit).
volatile std::sig_atomic_t g_stop_signal = 0;
std::atomic<bool> g_installed{false};
std::atomic<bool> g_finish_in_flight{false};
std::atomic<unsigned> g_grace_seconds{30};
std::atomic<const char*> g_message{nullptr};
bool g_terminal = false;  // stderr is a terminal: the progress line may be open

static_assert(std::atomic<const char*>::is_always_lock_free);
static_assert(std::atomic<unsigned>::is_always_lock_free);

void WriteAll(const char* text, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(STDERR_FILENO, text, size);
    if (n <= 0) return;
    text += n;
    size -= static_cast<std::size_t>(n);
  }
}

[[noreturn]] void StopNow() {
  if (const char* message = g_message.load()) {
    if (g_terminal) WriteAll("\n", 1);
    WriteAll(message, std::strlen(message));
    WriteAll("\n", 1);
  }
  ::_exit(kExitResumable);
}

std::int64_t NowNanoseconds() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe
  return std::int64_t{now.tv_sec} * 1'000'000'000 + now.tv_nsec;
}

// One event often arrives as several signals within milliseconds: Ctrl-C
// reaches every process of the group, a batch system signals the job's
// processes while its batch shell forwards the same signal, mpirun forwards
// what the ranks also get. Repeats within this window are that one event.
constexpr std::int64_t kRepeatWindowNanoseconds = 1'000'000'000;
std::atomic<std::int64_t> g_first_signal_time{0};
static_assert(std::atomic<std::int64_t>::is_always_lock_free);

extern "C" void OnStopSignal(int signal) {
  // Outside the computation of tiles: stop now.
  if (!g_finish_in_flight.load()) StopNow();
  if (g_stop_signal != 0) {
    // A deliberate second signal: stop now, dropping the tiles in flight.
    if (NowNanoseconds() - g_first_signal_time.load() > kRepeatWindowNanoseconds) StopNow();
    return;
  }
  g_first_signal_time = NowNanoseconds();
  g_stop_signal = signal;
  ::alarm(g_grace_seconds.load());
}

extern "C" void OnGraceExpired(int) { StopNow(); }

void Catch(int signal, void (*handler)(int)) {
  struct sigaction action {};
  action.sa_handler = handler;
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  // One handler at a time: a SIGINT cannot interrupt the SIGTERM handler.
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  sigaddset(&action.sa_mask, SIGUSR1);
  sigaddset(&action.sa_mask, SIGALRM);
  sigaction(signal, &action, nullptr);
}

// The signals the handlers catch, and the mask main started with.
sigset_t StopSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);
  return signals;
}
sigset_t g_mask_before_hold;
bool g_held = false;

}  // namespace

void HoldStopSignals() {
  const sigset_t signals = StopSignals();
  g_held = ::pthread_sigmask(SIG_BLOCK, &signals, &g_mask_before_hold) == 0;
}

void ReleaseStopSignals() {
  if (g_held) ::pthread_sigmask(SIG_SETMASK, &g_mask_before_hold, nullptr);
  g_held = false;
}

void InstallStopHandlers() {
  g_terminal = ::isatty(STDERR_FILENO) != 0;
  Catch(SIGINT, OnStopSignal);
  Catch(SIGTERM, OnStopSignal);
  Catch(SIGUSR1, OnStopSignal);
  Catch(SIGALRM, OnGraceExpired);
  g_installed = true;
  // A signal held since main began is taken here, by the handler.
  const sigset_t signals = StopSignals();
  ::pthread_sigmask(SIG_UNBLOCK, &signals, nullptr);
  g_held = false;
}

bool StopHandlersInstalled() { return g_installed.load(); }

void SetStopMessage(const std::string& line) {
  // Never freed: a handler may be reading the previous one.
  char* copy = new char[line.size() + 1];
  std::memcpy(copy, line.c_str(), line.size() + 1);
  g_message.store(copy);
}

bool StopRequested() { return g_stop_signal != 0; }

StopModeScope::StopModeScope(StopMode mode, double grace_seconds)
    : previous_(g_finish_in_flight.load() ? StopMode::kFinishInFlight : StopMode::kExitAtOnce),
      previous_grace_(g_grace_seconds.load()) {
  const double whole = std::ceil(grace_seconds);
  g_grace_seconds = whole >= 1 ? (whole < 1e6 ? static_cast<unsigned>(whole) : 1000000u) : 1u;
  g_finish_in_flight = mode == StopMode::kFinishInFlight;
}

StopModeScope::~StopModeScope() {
  g_grace_seconds = static_cast<unsigned>(previous_grace_);
  g_finish_in_flight = previous_ == StopMode::kFinishInFlight;
}

void ExitIfStopRequested() {
  if (StopRequested()) StopNow();
}

}  // namespace atlas
