#include "sph/run/observer.hpp"

#include <optional>
#include <string>

#include "sph/parallel/records.hpp"

namespace sph {

std::vector<std::pair<std::string, double>> RunView::stage_seconds() const {
    std::vector<std::pair<std::string, double>> stages;
    for (const StageTimers* timers : {&simulation_.timers(), &loop_timers_}) {
        for (std::size_t s = 0; s < timers->names().size(); ++s)
            stages.emplace_back(timers->names()[s], timers->seconds()[s]);
    }
    return stages;
}

ExchangeTraffic RunView::exchange_traffic() const {
    ExchangeTraffic total = simulation_.exchange_traffic();
    std::int64_t sums[] = {total.messages, total.bytes, total.all_rank_bytes};
    simulation_.comm().sum_all(sums);
    total.messages = sums[0];
    total.bytes = sums[1];
    total.all_rank_bytes = sums[2];
    return total;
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

// The loop itself; run_to_end adds what happens when an output fails. `kept_at_failure` says
// whether a failed run's state was kept in a checkpoint.
void run_observed(Simulation& simulation, Observers& observers, const RunControl& control, StageTimers& loop_timers,
                  int observe, int keep, const RunView& view, bool& kept_at_failure) {
    Comm& comm = simulation.comm();
    std::string failure;
    // The step count at which each observer last acted, so that the final state is seen once.
    std::vector<long> acted(observers.size(), -1);
    const auto act = [&](std::size_t k, Observer& observer) {
        observer.observe(view);
        acted[k] = simulation.steps_done();
    };
    // A checkpoint of the current state. Normally false when an observer failed on any rank
    // meanwhile; after a failure, whether one was written: observers whose files cannot be
    // continued refuse, and the last periodic checkpoint stays.
    const auto make_checkpoint = [&](bool after_failure) {
        if (!control.write_checkpoint) return !after_failure;
        auto timer = loop_timers.time(keep);
        NamedValues states;
        std::string refused;
        notify(observers, after_failure ? refused : failure, [&](std::size_t, Observer& o) {
            std::string state = after_failure ? o.checkpoint_after_failure(view) : o.checkpoint(view);
            if (!o.name().empty()) states.emplace_back(std::string(o.name()), std::move(state));
        });
        // The observers' files are whole up to this state before the checkpoint says so.
        if (comm.any(!(after_failure ? refused : failure).empty())) return false;
        on_all_ranks(comm, [&] { control.write_checkpoint(simulation, states); });
        return true;
    };
    {
        auto timer = loop_timers.time(observe);
        if (control.resumed != nullptr) {
            // Every observer saw this state in the run that wrote the checkpoint.
            notify(observers, failure, [&](std::size_t k, Observer& o) {
                std::string saved;
                for (const auto& [name, state] : *control.resumed) {
                    if (name == o.name()) saved = state;
                }
                o.resume(view, saved);
                acted[k] = simulation.steps_done();
            });
        } else {
            notify(observers, failure, [&](std::size_t k, Observer& o) {
                if (o.trigger().at_start) act(k, o);
            });
        }
        agree(comm, failure);
    }
    std::optional<Unstable> unstable;
    bool stopped = false;  // by a signal, or by a failure
    while (!simulation.finished()) {
        // A failure held on its rank goes to the others in the next step's own reduction, like a
        // signal: every rank keeps calling every observer until then, so all take part in the
        // same collectives, and all stop after the same step at no cost of their own.
        if (!failure.empty() || (control.stop_wanted && control.stop_wanted())) simulation.request_stop();
        try {
            simulation.step();
        } catch (const Unstable& stop) {
            // Every rank stops at the same step: the simulation is back at its last good state,
            // which the observers' finish writes (output.txt, run.json, a .vtp).
            unstable = stop;
            break;
        }
        {
            auto timer = loop_timers.time(observe);
            notify(observers, failure, [&](std::size_t k, Observer& o) {
                if (o.trigger().fires_after(simulation.clock())) act(k, o);
            });
        }
        // Every rank learnt of a stop after the same step, from the step's own reduction.
        if (simulation.stop_requested()) {
            stopped = true;
            break;
        }
        const StepClock& clock = simulation.clock();
        if (control.checkpoint_every > 0 && clock.at_output && clock.outputs % control.checkpoint_every == 0 &&
            !simulation.finished() && !make_checkpoint(false)) {
            stopped = true;
            break;
        }
    }
    // The state a stopped run continues from, and that of a completed run, which a restart with a
    // longer T extends: kept before the final state's own frame, which a run that goes on past
    // this state would not have made. A failed run keeps the state it reached, so that once the
    // disk or the display is back it goes on from there.
    if (!unstable) {
        bool failed = comm.any(!failure.empty());
        if (!failed && (stopped || control.checkpoint_every > 0)) failed = !make_checkpoint(false);
        if (failed) {
            try {
                kept_at_failure = make_checkpoint(true);
            } catch (const RankFailure&) {  // the checkpoint's own write failed: the first failure is the one told
            }
            agree(comm, failure);  // throws on every rank; run_to_end has the observers finish
        }
    }
    auto timer = loop_timers.time(observe);
    if (!unstable && !stopped) {
        notify(observers, failure, [&](std::size_t k, Observer& o) {
            if (o.trigger().at_final_state && acted[k] != simulation.steps_done()) act(k, o);
        });
    }
    notify(observers, failure, [&](std::size_t, Observer& o) { o.finish(view); });
    agree(comm, failure);
    if (unstable) throw *unstable;
    if (stopped) {
        throw Interrupted("stopped by a signal after step " + std::to_string(simulation.steps_done()) +
                          ", with a checkpoint");
    }
}

void run_to_end(Simulation& simulation, Observers& observers, const RunControl& control) {
    StageTimers loop_timers;
    const int observe = loop_timers.add("observe");
    const int keep = loop_timers.add("checkpoint");
    std::string failed;
    const RunView view(simulation, loop_timers, &failed);
    bool kept_at_failure = false;
    try {
        run_observed(simulation, observers, control, loop_timers, observe, keep, view, kept_at_failure);
    } catch (RankFailure& failure) {
        failure.checkpoint_kept = kept_at_failure;
        // Every rank is here, from the same agreement: the observers still finish, each on its
        // own (the one that failed may fail again), so that every file is consistent up to this
        // state and run.json says "failed" with the message; then the failure goes on.
        failed = *failure.what() != '\0' ? failure.what() : "an output failed on another rank";
        std::string again;
        notify(observers, again, [&](std::size_t, Observer& o) { o.finish(view); });
        throw;
    }
}

}  // namespace sph
