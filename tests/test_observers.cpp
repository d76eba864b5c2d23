// The loop calls each observer when its trigger fires, and only then: at the start, at every K-th
// output time or step, and at the final state of a completed run unless it acted there already.
#include <gtest/gtest.h>

#include "sph/io/run_config.hpp"
#include "sph/run/observer.hpp"

namespace sph {
namespace {

// Records the step count and time of every state it is shown.
class Recorder final : public Observer {
public:
    explicit Recorder(Trigger trigger) : Observer(trigger) {}
    void observe(const RunView& run) override {
        steps.push_back(run.clock().steps);
        times.push_back(run.clock().time);
    }
    void finish(const RunView& run) override { finished_at = run.clock().steps; }
    std::vector<long> steps;
    std::vector<double> times;
    long finished_at = -1;
};

struct Recorders {
    Recorder *every3, *every4_steps, *final_only, *at_start;
};

Recorders run_with(Observers& observers, const std::vector<std::string>& args) {
    std::vector<std::string> all = {"--case", "one-particle"};
    all.insert(all.end(), args.begin(), args.end());
    auto every3 = std::make_unique<Recorder>(Trigger{.at_start = true, .every_output = 3, .at_final_state = true});
    auto every4 = std::make_unique<Recorder>(Trigger{.every_step = 4});
    auto final_only = std::make_unique<Recorder>(Trigger{.at_final_state = true});
    auto start = std::make_unique<Recorder>(Trigger{.at_start = true});
    Recorders recorders{every3.get(), every4.get(), final_only.get(), start.get()};
    for (auto* o : {every3.release(), every4.release(), final_only.release(), start.release()}) {
        observers.emplace_back(o);
    }
    SerialComm comm;
    Simulation simulation(load_run_config(all).scene, comm);
    run_to_end(simulation, observers);
    return recorders;
}

TEST(Observers, TriggersFireAtTheirMomentsAndTheFinalStateOnce) {
    Observers observers;
    const Recorders run = run_with(observers, {"--T", "0.001"});  // 10 steps: outputs 3, 6, 9, and the final 10
    EXPECT_EQ(run.every3->steps, (std::vector<long>{0, 3, 6, 9, 10}));
    EXPECT_EQ(run.every4_steps->steps, (std::vector<long>{4, 8}));
    EXPECT_EQ(run.final_only->steps, (std::vector<long>{10}));
    EXPECT_EQ(run.at_start->steps, (std::vector<long>{0}));
    for (const Recorder* r : {run.every3, run.every4_steps, run.final_only, run.at_start}) EXPECT_EQ(r->finished_at, 10);

    Observers again;
    const Recorders whole = run_with(again, {"--T", "0.0012"});  // 12 steps: the final state is an output time
    EXPECT_EQ(whole.every3->steps, (std::vector<long>{0, 3, 6, 9, 12}));
}

TEST(Observers, OutputTriggersCountOutputTimesNotSteps) {
    // Adaptive steps of at most 2.5e-5 s with output times every 1e-4 s: four steps per output.
    Observers observers;
    const Recorders run = run_with(observers, {"--T", "0.001", "--dt-mode", "adaptive", "--dt-max", "2.5e-5"});
    ASSERT_EQ(run.every3->times.size(), 5u);
    EXPECT_EQ(run.every3->steps, (std::vector<long>{0, 12, 24, 36, 40}));
    for (std::size_t k = 1; k < 4; ++k) EXPECT_DOUBLE_EQ(run.every3->times[k], 3e-4 * static_cast<double>(k));
    EXPECT_DOUBLE_EQ(run.every3->times[4], 1e-3);
}

TEST(Observers, AnUnstableRunGetsNoFinalStateButEveryFinish) {
    Observers observers;
    EXPECT_THROW(run_with(observers, {"--T", "0.01", "--blow-up-speed", "1e-6"}), Unstable);
    auto* every3 = static_cast<Recorder*>(observers[0].get());
    auto* final_only = static_cast<Recorder*>(observers[2].get());
    EXPECT_EQ(every3->steps, (std::vector<long>{0}));
    EXPECT_TRUE(final_only->steps.empty());
    EXPECT_EQ(final_only->finished_at, 0);  // finished, with the last good state
}

}  // namespace
}  // namespace sph
