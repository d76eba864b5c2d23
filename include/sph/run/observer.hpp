#pragma once
// Observers turn a run into files and messages. The solver calls each one at the start, after
// every step and at the end on every rank; each decides for itself when it acts (every k steps,
// at the end) and gets read-only access to the simulation. Observers that need the whole set call
// the collective Simulation::gather at the same steps on every rank; only rank 0 writes files.
// The one rule: an observer makes its collective calls before anything that can fail on one rank
// only (a write), so that a failure never leaves the ranks in different collectives.
// A scene that asks for no output constructs no observer.

#include <memory>
#include <stdexcept>
#include <vector>

#include "sph/run/simulation.hpp"

namespace sph {

class Observer {
public:
    virtual ~Observer() = default;
    /// The initial state, after mass rescaling.
    virtual void start(const Simulation&) {}
    virtual void after_step(const Simulation&) {}
    virtual void finish(const Simulation&) {}
};

using Observers = std::vector<std::unique_ptr<Observer>>;

/// Thrown on every rank when an action failed on one of them. what() is the failure's message on
/// the rank where it happened and empty on the others, so that exactly one rank reports it.
class RankFailure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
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

/// Runs the simulation to its last step, calling the observers; their time counts as the stage
/// "observe" in the simulation's timers. Throws RankFailure on every rank if an observer failed
/// on any. When the run goes unstable the observers still finish, with the last good state, and
/// then Unstable is rethrown.
void run_to_end(Simulation& simulation, Observers& observers);

}  // namespace sph
