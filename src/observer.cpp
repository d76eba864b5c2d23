#include "sph/observer.hpp"

#include <string>

namespace sph {

void run_to_end(Simulation& simulation, Observers& observers) {
    const int observe = simulation.timers().add("observe");
    Comm& comm = simulation.comm();
    {
        auto timer = simulation.timers().time(observe);
        on_all_ranks(comm, [&] {
            for (auto& observer : observers) observer->start(simulation);
        });
    }
    // A failure is held on its rank and the ranks agree every few steps: all of them keep taking
    // part in the same collectives meanwhile, and the agreement costs one reduction per interval.
    constexpr long agreement_interval = 64;
    std::string failure;
    while (simulation.steps_done() < simulation.total_steps()) {
        simulation.step();
        auto timer = simulation.timers().time(observe);
        if (failure.empty()) {
            try {
                for (auto& observer : observers) observer->after_step(simulation);
            } catch (const std::exception& error) {
                failure = error.what();
                if (failure.empty()) failure = "observer failed";
            }
        }
        const bool last = simulation.steps_done() == simulation.total_steps();
        if (last || simulation.steps_done() % agreement_interval == 0) {
            on_all_ranks(comm, [&] {
                if (!failure.empty()) throw std::runtime_error(failure);
            });
        }
    }
    auto timer = simulation.timers().time(observe);
    on_all_ranks(comm, [&] {
        for (auto& observer : observers) observer->finish(simulation);
    });
}

}  // namespace sph
