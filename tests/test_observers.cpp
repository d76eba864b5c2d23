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
    for (const Recorder* r : {run.every3, run.every4_steps, run.final_only, run.at_start})
        EXPECT_EQ(r->finished_at, 10);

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

// Fails when shown step `fails_at`, and can (or cannot) say how to continue after that.
class FailingOutput final : public Observer {
public:
    FailingOutput(long fails_at, bool can_continue)
        : Observer({.every_step = 1}), fails_at_(fails_at), can_continue_(can_continue) {}
    void observe(const RunView& run) override {
        if (run.clock().steps == fails_at_) throw std::runtime_error("the disk is full");
    }
    std::string_view name() const override { return "failing"; }
    std::string checkpoint(const RunView&) override { return "whole"; }
    std::string checkpoint_after_failure(const RunView&) override {
        if (!can_continue_) throw std::runtime_error("lost lines");
        return "whole up to step " + std::to_string(fails_at_ - 1);
    }

private:
    long fails_at_;
    bool can_continue_;
};

TEST(Observers, AFailedOutputStopsTheRunAfterTheNextStepWithACheckpointOfThatState) {
    for (const bool can_continue : {true, false}) {
        SCOPED_TRACE(can_continue ? "every observer can continue" : "one observer cannot continue");
        Observers observers;
        observers.push_back(std::make_unique<FailingOutput>(5, can_continue));
        auto* recorder =
            static_cast<Recorder*>(observers.emplace_back(std::make_unique<Recorder>(Trigger{.every_step = 1})).get());
        SerialComm comm;
        Simulation simulation(load_run_config({"--case", "one-particle", "--T", "0.01"}).scene, comm);
        std::vector<long> checkpoint_steps;
        NamedValues kept;
        RunControl control;
        control.write_checkpoint = [&](const Simulation& state, const NamedValues& states) {
            checkpoint_steps.push_back(state.steps_done());
            kept = states;
        };
        try {
            run_to_end(simulation, observers, control);
            ADD_FAILURE() << "a failed output did not stop the run";
        } catch (const RankFailure& failure) {
            EXPECT_STREQ(failure.what(), "the disk is full");
            EXPECT_EQ(failure.checkpoint_kept, can_continue);
        }
        // The failure at step 5 reaches every rank in step 6's own reduction: the run stops there,
        // of 100 steps, and every observer finishes with that state.
        EXPECT_EQ(simulation.steps_done(), 6);
        EXPECT_EQ(recorder->steps, (std::vector<long>{1, 2, 3, 4, 5, 6}));
        EXPECT_EQ(recorder->finished_at, 6);
        if (can_continue) {
            EXPECT_EQ(checkpoint_steps, (std::vector<long>{6}));
            EXPECT_EQ(kept, (NamedValues{{"failing", "whole up to step 4"}}));
        } else {
            EXPECT_TRUE(checkpoint_steps.empty()) << "a checkpoint that an observer cannot continue from";
        }
    }
}

}  // namespace
}  // namespace sph
