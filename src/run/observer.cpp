#include "sph/run/observer.hpp"

#include <optional>
#include <string>

namespace sph {
namespace {

// Calls `call` on every observer, each on its own: one that throws must not keep the others
// from their collectives (gathers), or the ranks would wait for each other forever. The first
// failure on this rank is kept in `failure`.
template <typename Call>
void notify_all(Observers& observers, std::string& failure, Call&& call) {
    for (auto& observer : observers) {
        try {
            call(*observer);
        } catch (const std::exception& error) {
            if (failure.empty()) failure = *error.what() != '\0' ? error.what() : "an output failed";
        }
    }
}

void agree(Comm& comm, const std::string& failure) {
    on_all_ranks(comm, [&] {
        if (!failure.empty()) throw std::runtime_error(failure);
    });
}

}  // namespace

void run_to_end(Simulation& simulation, Observers& observers) {
    const int observe = simulation.timers().add("observe");
    Comm& comm = simulation.comm();
    std::string failure;
    {
        auto timer = simulation.timers().time(observe);
        notify_all(observers, failure, [&](Observer& o) { o.start(simulation); });
        agree(comm, failure);
    }
    // A failure is held on its rank and the ranks agree every few steps: meanwhile every rank
    // keeps calling every observer, so all take part in the same collectives, and the agreement
    // costs one reduction per interval instead of one per step.
    constexpr long agreement_interval = 64;
    std::optional<Unstable> unstable;
    while (!simulation.finished()) {
        try {
            simulation.step();
        } catch (const Unstable& stop) {
            // Every rank stops at the same step: the simulation is back at its last good state,
            // which the observers' finish writes (output.txt, run.json, a .vtp).
            unstable = stop;
            break;
        }
        auto timer = simulation.timers().time(observe);
        notify_all(observers, failure, [&](Observer& o) { o.after_step(simulation); });
        if (simulation.steps_done() % agreement_interval == 0) agree(comm, failure);
    }
    auto timer = simulation.timers().time(observe);
    notify_all(observers, failure, [&](Observer& o) { o.finish(simulation); });
    agree(comm, failure);
    if (unstable) throw *unstable;
}

}  // namespace sph
