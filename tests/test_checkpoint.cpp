// Checkpoints: the state a run writes reads back whole, and a run continued from it in a new
// simulation takes the same steps to the bit; a file that is cut, corrupt, of another version or
// of another scene is refused with a message that says which.
#include <gtest/gtest.h>

#include <bit>

#include "sph/io/byte_codec.hpp"
#include "sph/io/checkpoint_file.hpp"
#include "sph/io/run_config.hpp"
#include "scheme_cases.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

Scene dam_break(const char* scheme, const char* mode) {
    // dt = 5e-4 binds the acoustic limit in adaptive mode: unequal steps and landings.
    return load_run_config({"--case", "dam-break", "--T", "0.1", "--dt", "5e-4", "--scheme", scheme, "--dt-mode", mode})
        .scene;
}

Checkpoint checkpoint_of(const Simulation& run) {
    return {scene_fingerprint(run.scene()), run.whole_state(), {{"an observer", std::string("\0state\xff", 7)}}};
}

using Case = testing::SchemeCase;

class CheckpointResume : public ::testing::TestWithParam<Case> {};

TEST_P(CheckpointResume, ANewSimulationContinuesFromTheDecodedStateToTheSameBits) {
    const Scene scene = dam_break(GetParam().scheme, GetParam().mode);
    SerialComm comm;
    Simulation first(scene, comm);
    for (int s = 0; s < 70; ++s) first.step();
    const std::string bytes = encode_checkpoint(checkpoint_of(first));
    while (!first.finished()) first.step();

    const Checkpoint read = decode_checkpoint(bytes);
    EXPECT_EQ(read.scene, scene_fingerprint(scene));
    ASSERT_EQ(read.observers.size(), 1u);
    EXPECT_EQ(read.observers[0].second, std::string("\0state\xff", 7));
    EXPECT_EQ(read.state.stepping.clock.steps, 70);
    Simulation second(scene, comm);
    second.resume(read.state);
    EXPECT_EQ(second.steps_done(), 70);
    while (!second.finished()) second.step();

    EXPECT_EQ(second.steps_done(), first.steps_done());
    const Particles a = first.gather(), b = second.gather();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t id = 0; id < a.size(); ++id) {
        ASSERT_EQ(bits(a.x[id]), bits(b.x[id])) << id;
        ASSERT_EQ(bits(a.y[id]), bits(b.y[id])) << id;
        ASSERT_EQ(bits(a.vx[id]), bits(b.vx[id])) << id;
        ASSERT_EQ(bits(a.vy[id]), bits(b.vy[id])) << id;
    }
    EXPECT_EQ(bits(first.energies().total), bits(second.energies().total));
    // The run's tallies carry over too: the accuracy it reports is that of the whole run.
    const ErrorProxies p = first.error_proxies(), q = second.error_proxies();
    EXPECT_EQ(bits(p.mean_density_deviation), bits(q.mean_density_deviation));
    EXPECT_EQ(bits(p.wall_energy_removed), bits(q.wall_energy_removed));
    EXPECT_EQ(bits(p.max_speed), bits(q.max_speed));
    EXPECT_EQ(first.step_record().steps(), second.step_record().steps());
    EXPECT_EQ(bits(first.step_record().dt_range().sum), bits(second.step_record().dt_range().sum));
}

INSTANTIATE_TEST_SUITE_P(Schemes, CheckpointResume, testing::every_scheme_and_mode(), testing::scheme_case_name);

std::string refusal(const std::string& bytes) {
    try {
        decode_checkpoint(bytes);
    } catch (const std::runtime_error& error) {
        return error.what();
    }
    return "accepted";
}

TEST(CheckpointFile, EveryCutEveryFlippedBitAndAnotherVersionAreRefused) {
    SerialComm comm;
    Simulation run(dam_break("coursework", "fixed"), comm);
    for (int s = 0; s < 5; ++s) run.step();
    const std::string bytes = encode_checkpoint(checkpoint_of(run));
    ASSERT_EQ(refusal(bytes), "accepted");
    for (std::size_t length = 0; length < bytes.size(); length += 97) {
        const std::string message = refusal(bytes.substr(0, length));
        EXPECT_TRUE(message == "not an sph-vis checkpoint" || message.find("cut short") == 0) << length << ": " << message;
    }
    EXPECT_EQ(refusal(bytes.substr(0, bytes.size() - 1)).find("cut short"), 0u);
    EXPECT_EQ(refusal(bytes + "x").find("cut short or padded"), 0u);
    // One flipped bit anywhere after the magic: caught by the length, the version or the checksum.
    for (std::size_t at = 19; at < bytes.size(); at += 131) {
        std::string damaged = bytes;
        damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
        EXPECT_NE(refusal(damaged), "accepted") << at;
    }
    std::string other_version = bytes;
    other_version[19] = 3;  // the version's low byte follows the 19-byte magic
    EXPECT_EQ(refusal(other_version), "checkpoint version 3; this sph-vis reads version 2");
    EXPECT_EQ(refusal("PNG and such"), "not an sph-vis checkpoint");
}

TEST(CheckpointFile, ALengthLargerThanTheBytesLeftIsRefusedBeforeAnyAllocation) {
    ByteWriter writer;
    writer.u64(std::uint64_t{1} << 60);  // a corrupt count of 2^60 doubles
    ByteReader reader(writer.bytes());
    EXPECT_THROW(reader.f64s(), TruncatedBytes);
}

TEST(CheckpointFile, TheSceneDifferenceNamesTheKey) {
    SerialComm comm;
    const Scene scene = dam_break("coursework", "fixed");
    Simulation run(scene, comm);
    const Checkpoint checkpoint = checkpoint_of(run);
    EXPECT_EQ(scene_difference(checkpoint, scene), "");
    Scene longer = scene;
    longer.params.T = 5;  // a restart may extend the run
    longer.name = "renamed";
    longer.visuals.frame_every = 7;
    EXPECT_EQ(scene_difference(checkpoint, longer), "");
    Scene finer = scene;
    finer.params.h = 0.005;
    EXPECT_EQ(scene_difference(checkpoint, finer), "h is 0.01 there, 0.005 here");
    Scene second_order = scene;
    second_order.stepping.scheme = Scheme::second_order;
    EXPECT_EQ(scene_difference(checkpoint, second_order), "scheme is coursework there, second-order here");
    Scene more = scene;
    more.particles.points.push_back({0.5, 0.5});
    EXPECT_NE(scene_difference(checkpoint, more), "");
}

}  // namespace
}  // namespace sph
