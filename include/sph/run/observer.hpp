#pragma once
// Observers turn a run into files and messages. Each says when it wants to act with a Trigger,
// which the loop (run_to_end) evaluates, and sees the run through a read-only RunView. Observers
// that need the whole set call the collective RunView::gather at the same moments on every rank
// (their triggers are the same everywhere); only rank 0 writes files. The one rule: an observer
// makes its collective calls before anything that can fail on one rank only (a write), so that
// a failure never leaves the ranks in different collectives.
// A scene that asks for no output constructs no observer.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sph/run/run_view.hpp"
#include "sph/run/simulation.hpp"

namespace sph {

/// When an observer acts.
struct Trigger {
    bool at_start = false;        ///< the initial state, after mass rescaling
    long every_output = 0;        ///< at every K-th output time t = K dt, 2K dt, ...; 0: never
    long every_step = 0;          ///< after every K-th step; 0: never
    bool at_final_state = false;  ///< the final state of a completed run, unless it acted there already

    /// Whether it fires for the state after a step.
    bool fires_after(const StepClock& clock) const {
        return (every_step > 0 && clock.steps % every_step == 0) ||
               (every_output > 0 && clock.at_output && clock.outputs % every_output == 0);
    }
};

/// Values by name: what observers keep in a checkpoint.
using NamedValues = std::vector<std::pair<std::string, std::string>>;

class Observer {
public:
    explicit Observer(Trigger trigger) : trigger_(trigger) {}
    virtual ~Observer() = default;
    const Trigger& trigger() const { return trigger_; }
    /// The state, whenever the trigger fires.
    virtual void observe(const RunView&) {}
    /// Once at the end, completed, unstable (then with the last good state) or interrupted:
    /// close, write, report.
    virtual void finish(const RunView&) {}

    /// The name a checkpoint keeps this observer's state under; empty: it keeps none.
    virtual std::string_view name() const { return {}; }
    /// A checkpoint of the current state is being made (after this observer saw the state, if its
    /// trigger fired): make the files whole up to it and return what is needed to continue from
    /// it (rank 0's is kept). Collective, like observe.
    virtual std::string checkpoint(const RunView&) { return {}; }
    /// The same after an output failed (this observer's or another's), so that a restart can go
    /// on from the state the run reached instead of the last periodic checkpoint: what is needed
    /// to continue with this observer's files as they are; throws if they are not whole up to a
    /// point a restart can continue from. Collective.
    virtual std::string checkpoint_after_failure(const RunView& run) { return checkpoint(run); }
    /// The run continues from a checkpoint instead of starting: `saved` is what checkpoint()
    /// returned then (empty if nothing). Instead of the at_start observation.
    virtual void resume(const RunView&, const std::string& /*saved*/) {}

private:
    Trigger trigger_;
};

using Observers = std::vector<std::unique_ptr<Observer>>;

/// Thrown on every rank when an action failed on one of them. what() is the failure's message on
/// the rank where it happened and empty on the others, so that exactly one rank reports it.
class RankFailure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
    /// Whether the state the run reached was kept in a checkpoint despite the failure.
    bool checkpoint_kept = false;
};

/// Runs `action` on every rank and agrees on its outcome: if it threw on any rank, every rank
/// throws RankFailure. Collective; costs one reduction on more than one rank.
template <typename Action>
void on_all_ranks(Comm& comm, Action&& action) {
    std::string failure;
    bool failed = false;
    try {
        action();
    } catch (const std::exception& error) {
        failure = error.what();
        failed = true;
    }
    if (comm.size() == 1 ? failed : comm.any(failed)) throw RankFailure(failure);
}

/// Thrown on every rank when the run stopped early because it was asked to (a signal), after its
/// checkpoint and the observers' finish.
class Interrupted : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Checkpoints, restarts and stops: what the loop does besides stepping and observing.
struct RunControl {
    /// Writes a checkpoint of the simulation's current state with the observers' states (by
    /// name). Collective; null: no checkpoints.
    std::function<void(const Simulation&, const NamedValues&)> write_checkpoint;
    /// Output times between checkpoints (0: none); with any, the final state gets one too.
    long checkpoint_every = 0;
    /// The observers' states when the run continues from a checkpoint (null: a fresh start).
    const NamedValues* resumed = nullptr;
    /// Polled after every step on every rank: true when this process was asked to stop.
    std::function<bool()> stop_wanted;
};

/// Runs the simulation to its last step, calling the observers when their triggers fire; their
/// time counts as the stage "observe". When an observer fails on any rank, every rank stops after
/// the next step, a checkpoint of that state is written if every observer can continue from it,
/// the observers finish and RankFailure is thrown on every rank. When the run goes unstable the observers still finish,
/// with the last good state, and then Unstable is rethrown. When a rank is asked to stop, every rank stops after the
/// same step, a checkpoint is written, the observers finish and Interrupted is thrown.
void run_to_end(Simulation& simulation, Observers& observers, const RunControl& control = {});

}  // namespace sph
