#include "sph/observer.hpp"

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
    while (simulation.steps_done() < simulation.total_steps()) {
        simulation.step();
        auto timer = simulation.timers().time(observe);
        on_all_ranks(comm, [&] {
            for (auto& observer : observers) observer->after_step(simulation);
        });
    }
    auto timer = simulation.timers().time(observe);
    on_all_ranks(comm, [&] {
        for (auto& observer : observers) observer->finish(simulation);
    });
}

}  // namespace sph
