// SIGINT, SIGTERM and SIGUSR1 during a run: stop soon, lose nothing
// finished, and always exit with 75 (EX_TEMPFAIL, "resumable") — a batch
// system requeues on it, and `--resume` continues. SIGUSR1 is for runs under
// Open MPI's mpirun, which forwards it to every rank and then exits with the
// ranks' 75; on SIGTERM mpirun ends the ranks itself within a second and
// exits 1 whatever they do (the finished tiles are safe all the same).
//
// Every file a run writes appears whole or not at all (tiles, atlas.csv,
// manifest.json and the PNGs are written to a temporary and renamed), so a
// run may stop at any instant like a SIGKILL would; the next run removes the
// temporaries. What the mode decides is only how long stopping may take:
//
// - kExitAtOnce (start-up, assembly of the result, drawing): the handler
//   writes the stop message and exits 75 at once.
// - kFinishInFlight (the tiles are being computed): the handler records the
//   signal; the threads finish the tiles they are on and claim no more, and
//   the sweep returns "interrupted". Should that take longer than the grace
//   period (a tile can take minutes; a batch system kills soon after its
//   warning), or should a second signal arrive (more than a second after the
//   first: closer repeats are one event delivered twice, e.g. by the batch
//   system and by the batch shell forwarding it), the process exits 75 at
//   once.
//
//   atlas::InstallStopHandlers();                 // first thing of `atlas run`
//   atlas::SetStopMessage("atlas: interrupted; continue with `atlas run --out d --resume`");
//   {
//     atlas::StopModeScope finishing(atlas::StopMode::kFinishInFlight, /*grace_seconds=*/30);
//     for (int tile = 0; tile < 64 && !atlas::StopRequested(); ++tile) {
//       // compute the tile
//     }
//   }
#ifndef ATLAS_SWEEP_ENGINE_STOP_SIGNAL_H_
#define ATLAS_SWEEP_ENGINE_STOP_SIGNAL_H_

#include <string>

namespace atlas {

// The exit status of a run stopped by a signal: resumable.
inline constexpr int kExitResumable = 75;  // EX_TEMPFAIL of <sysexits.h>

enum class StopMode { kExitAtOnce, kFinishInFlight };

// Catches SIGINT, SIGTERM and SIGUSR1 from now on (mode kExitAtOnce), and
// lets through any that HoldStopSignals held (the handler then takes it at
// once). Idempotent; call again after a library (MPI) may have installed
// handlers of its own.
void InstallStopHandlers();

// Blocks SIGINT, SIGTERM and SIGUSR1 in the calling thread (the first thing
// of main): one that arrives before the handlers are installed waits,
// pending, instead of killing the process by its default action, and is
// taken by InstallStopHandlers. ReleaseStopSignals gives a command that
// installs no handlers the signal mask main started with (a held signal
// then takes its default action).
void HoldStopSignals();
void ReleaseStopSignals();

// Whether the handlers are installed (a library caller without them keeps
// the default action of the signals).
bool StopHandlersInstalled();

// The line (without newline) the handler writes to stderr before it exits.
void SetStopMessage(const std::string& line);

// True once one of them arrived (with the handlers installed).
bool StopRequested();

// Sets the mode for the scope's lifetime; the previous one comes back after.
// `grace_seconds` (kFinishInFlight only) bounds the wait for the tiles in
// flight after the first signal; at least 1 s.
class StopModeScope {
 public:
  StopModeScope(StopMode mode, double grace_seconds = 30);
  ~StopModeScope();
  StopModeScope(const StopModeScope&) = delete;
  StopModeScope& operator=(const StopModeScope&) = delete;

 private:
  StopMode previous_;
  double previous_grace_;
};

// Exits 75 with the stop message if a stop was requested (for the points
// between phases where the next step would only be thrown away).
void ExitIfStopRequested();

}  // namespace atlas

#endif  // ATLAS_SWEEP_ENGINE_STOP_SIGNAL_H_
