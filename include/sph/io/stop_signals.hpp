#pragma once
// SIGTERM and SIGINT ask a run to stop: the first only sets a flag, which the loop reads after
// every step (the run then stops with a checkpoint, exit code 5) and which a wait for a child
// program (ffmpeg) passes on to that program. The handler resets itself (SA_RESETHAND), so a
// second signal ends the process at once.

namespace sph {

/// Installs the handlers; once, before the first step.
void catch_stop_signals();

/// Whether SIGTERM or SIGINT arrived; the signal's number, or 0.
int stop_signal();

}  // namespace sph
