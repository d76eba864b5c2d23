// The threads' shares: every share runs once per call, with the call's own work, whatever the
// number of shares from one call to the next; and the even shares cover their range once.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "sph/data/thread_shares.hpp"

namespace sph {
namespace {

TEST(ThreadShares, EveryShareOfEveryCallRunsOnceWithThatCallsWork) {
    // Calls of 2 to 5 shares in turn, back to back: a thread with no share in one call must not
    // be left looking at it when the next is set up (a team that let it crashed in the MPI tests).
    std::vector<long> ran(5, -1);
    std::atomic<long> runs{0};
    long expected = 0;
    for (long call = 0; call < 20000; ++call) {
        const std::size_t shares = 2 + static_cast<std::size_t>(call * 7 % 4);
        run_shares(shares, [&, call](std::size_t s) {
            ran[s] = call;
            runs.fetch_add(1, std::memory_order_relaxed);
        });
        expected += static_cast<long>(shares);
        for (std::size_t s = 0; s < shares; ++s) ASSERT_EQ(ran[s], call) << "share " << s << " of call " << call;
    }
    EXPECT_EQ(runs.load(), expected);
}

TEST(ThreadShares, AShareThatThrowsIsRethrownAfterTheOthersFinish) {
    std::vector<int> done(3, 0);
    const auto call = [&] {
        run_shares(3, [&](std::size_t s) {
            if (s == 1) throw std::runtime_error("share 1");
            done[s] = 1;
        });
    };
    EXPECT_THROW(call(), std::runtime_error);
    EXPECT_EQ(done[0] + done[2], 2);
}

TEST(ThreadShares, ACallFromInsideAShareRunsItsSharesOnThatThread) {
    // On the team, the inner call would wait for the outer one, which waits for it.
    std::vector<std::vector<int>> inner(3, std::vector<int>(4, 0));
    run_shares(3, [&](std::size_t outer) {
        run_shares(4, [&](std::size_t s) { inner[outer][s] += 1; });
    });
    for (const auto& shares : inner) EXPECT_EQ(shares, std::vector<int>(4, 1));
}

TEST(ThreadShares, EvenSharesCoverTheirRangeOnceAndRespectTheMinimum) {
    for (const std::size_t n : {0u, 1u, 4095u, 8192u, 102400u, 102401u}) {
        const EvenShares shares(n, {.threads = 3, .minimum_share = 4096});
        EXPECT_EQ(shares.count, std::max<std::size_t>(1, std::min<std::size_t>(3, n / 4096))) << n;
        std::size_t covered = 0;
        for (std::size_t s = 0; s < shares.count; ++s) {
            EXPECT_EQ(shares.begin(s), covered) << n;
            covered = shares.end(s);
        }
        EXPECT_EQ(covered, n);
    }
}

}  // namespace
}  // namespace sph
