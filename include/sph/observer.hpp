#pragma once
// Observers turn a run into files and messages. The solver calls each one at the start, after
// every step and at the end; each decides for itself when it acts (every k steps, at the end), and
// gets read-only access to the simulation. A scene that asks for no output constructs no observer.

#include <memory>
#include <vector>

#include "sph/simulation.hpp"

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

/// Runs the simulation to its last step, calling the observers; their time counts as the stage
/// "observe" in the simulation's timers.
void run_to_end(Simulation& simulation, Observers& observers);

}  // namespace sph
