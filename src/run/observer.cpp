#include "sph/run/observer.hpp"

#include <optional>
#include <string>

#include "sph/parallel/records.hpp"

namespace sph {

std::vector<std::pair<std::string, double>> RunView::stage_seconds() const {
    std::vector<std::pair<std::string, double>> stages;
    for (const StageTimers* timers : {&simulation_.timers(), &loop_timers_}) {
        for (std::size_t s = 0; s < timers->names().size(); ++s) stages.emplace_back(timers->names()[s], timers->seconds()[s]);
    }
    return stages;
}

std::vector<std::vector<std::pair<std::string, double>>> RunView::stage_seconds_per_rank() const {
    const auto mine = stage_seconds();
    std::vector<double> seconds;
    for (const auto& stage : mine) seconds.push_back(stage.second);
    std::vector<std::vector<std::pair<std::string, double>>> per_rank;
    for (const auto& from : gather_records<double>(simulation_.comm(), seconds)) {
        auto& row = per_rank.emplace_back();
        for (std::size_t s = 0; s < mine.size() && s < from.size(); ++s) row.emplace_back(mine[s].first, from[s]);
    }
    return per_rank;
}

namespace {

// Calls `call` on each observer in `which`, each on its own: one that throws must not keep the
// others from their collectives (gathers), or the ranks would wait for each other forever. The
// first failure on this rank is kept in `failure`.
template <typename Call>
void notify(Observers& observers, std::string& failure, Call&& call) {
    for (std::size_t k = 0; k < observers.size(); ++k) {
        try {
            call(k, *observers[k]);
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
    StageTimers loop_timers;
    const int observe = loop_timers.add("observe");
    const RunView view(simulation, loop_timers);
    Comm& comm = simulation.comm();
    std::string failure;
    // The step count at which each observer last acted, so that the final state is seen once.
    std::vector<long> acted(observers.size(), -1);
    const auto act = [&](std::size_t k, Observer& observer) {
        observer.observe(view);
        acted[k] = simulation.steps_done();
    };
    {
        auto timer = loop_timers.time(observe);
        notify(observers, failure, [&](std::size_t k, Observer& o) {
            if (o.trigger().at_start) act(k, o);
        });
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
        auto timer = loop_timers.time(observe);
        notify(observers, failure, [&](std::size_t k, Observer& o) {
            if (o.trigger().fires_after(simulation.clock())) act(k, o);
        });
        if (simulation.steps_done() % agreement_interval == 0) agree(comm, failure);
    }
    auto timer = loop_timers.time(observe);
    if (!unstable) {
        notify(observers, failure, [&](std::size_t k, Observer& o) {
            if (o.trigger().at_final_state && acted[k] != simulation.steps_done()) act(k, o);
        });
    }
    notify(observers, failure, [&](std::size_t, Observer& o) { o.finish(view); });
    agree(comm, failure);
    if (unstable) throw *unstable;
}

}  // namespace sph
