#include "sph/data/thread_shares.hpp"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace sph {
namespace {

// True on a thread while it runs a share: a call of run_shares from there runs its shares itself.
thread_local bool inside_a_share = false;

// The threads that run shares 1, 2, ... of every run_shares call (the calling thread runs share 0),
// made when first needed and kept to the end of the process. Between calls they wait actively for
// a while, because a step's calls follow each other closely (at 102,400 particles on 2 threads:
// 1.8e7 particle-steps per second with 40 us of spinning before sleeping, 2.5e7 with the wait
// below), then sleep on a futex (std::atomic::wait), so that the cores are free for other work
// when the solver is in a long serial stage.
class Team {
public:
    ~Team() {
        const std::lock_guard lock(calls_);
        stopping_.store(true, std::memory_order_relaxed);
        generation_.fetch_add(1, std::memory_order_release);
        generation_.notify_all();
        for (std::thread& worker : workers_) worker.join();
    }

    void run(std::size_t shares, const std::function<void(std::size_t)>& body) {
        const std::lock_guard lock(calls_);  // one call at a time, from any thread
        // A new worker starts from the current generation: the next one is its first call.
        const std::uint32_t current = generation_.load(std::memory_order_relaxed);
        try {
            while (workers_.size() + 1 < shares && !cannot_grow_) {
                const std::size_t share = workers_.size() + 1;
                workers_.emplace_back([this, share, current] { work(share, current); });
            }
        } catch (const std::system_error&) {
            // The system gives no more threads (a process limit): the shares past the workers
            // there are run by the caller, the same work and the same results, only later.
            cannot_grow_ = true;
        }
        body_ = &body;
        shares_.store(shares, std::memory_order_relaxed);
        failures_.assign(shares, nullptr);
        // Every worker answers every call, those without a share in it too: so none can still be
        // looking at this call when the next one is set up, whatever their speed.
        remaining_.store(static_cast<std::uint32_t>(workers_.size()), std::memory_order_relaxed);
        generation_.store(current + 1, std::memory_order_release);
        generation_.notify_all();
        run_share(0);
        for (std::size_t share = workers_.size() + 1; share < shares; ++share) run_share(share);
        for (std::uint32_t left; (left = remaining_.load(std::memory_order_acquire)) != 0;)
            wait_while(remaining_, left);
        for (const std::exception_ptr& failure : failures_) {
            if (failure) std::rethrow_exception(failure);
        }
    }

private:
    void work(std::size_t share, std::uint32_t seen) {
        bool had_a_share = true;
        for (;;) {
            // A worker the last call did not need (the solver gave a core to the output) sleeps at
            // once instead of spinning beside the threads that have work.
            wait_while(generation_, seen, had_a_share);
            ++seen;  // the next generation: a call waits for every worker before the one after it
            if (stopping_.load(std::memory_order_relaxed)) return;
            had_a_share = share < shares_.load(std::memory_order_relaxed);
            if (had_a_share) run_share(share);
            if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) remaining_.notify_one();
        }
    }

    void run_share(std::size_t share) {
        inside_a_share = true;
        try {
            (*body_)(share);
        } catch (...) {
            failures_[share] = std::current_exception();
        }
        inside_a_share = false;
    }

    // Returns once `value` is no longer `old`: spins for 1,000 pauses (20 us here), then yields
    // the core 300 times (0.3 ms when nothing else wants it), then sleeps. The yields matter on a
    // machine with more threads than cores (ranks beside each other, other jobs): a thread that
    // only spun would hold the core that the thread it waits for needs, and a step of small
    // shares then took milliseconds. Not `eager`: sleeps at once.
    static void wait_while(const std::atomic<std::uint32_t>& value, std::uint32_t old, bool eager = true) {
        for (int spin = 0; eager && spin < 1000; ++spin) {
            if (value.load(std::memory_order_acquire) != old) return;
#if defined(__x86_64__) || defined(__i386__)
            __builtin_ia32_pause();
#endif
        }
        for (int turn = 0; eager && turn < 300; ++turn) {
            if (value.load(std::memory_order_acquire) != old) return;
            std::this_thread::yield();
        }
        value.wait(old, std::memory_order_acquire);
    }

    std::mutex calls_;
    std::vector<std::thread> workers_;
    std::atomic<std::uint32_t> generation_{0};  // one more per call; the workers wake on a change
    std::atomic<std::uint32_t> remaining_{0};   // workers that have not yet answered the current call
    // Written by the caller before the generation's release, read by the workers after it; the
    // next call writes them only once every worker has answered.
    const std::function<void(std::size_t)>* body_ = nullptr;
    std::atomic<std::size_t> shares_{0};
    std::vector<std::exception_ptr> failures_;
    std::atomic<bool> stopping_{false};
    bool cannot_grow_ = false;  // a thread failed to start: no more are asked for
};

}  // namespace

void run_shares(std::size_t shares, const std::function<void(std::size_t)>& body) {
    // One share, or a call from inside a share (the team is busy with the outer call, which
    // waits for this one): the shares in order, here. The same results, as they depend only on
    // the shares' indices.
    if (shares <= 1 || inside_a_share) {
        for (std::size_t share = 0; share < shares; ++share) body(share);
        return;
    }
    static Team team;
    team.run(shares, body);
}

std::size_t shares_for(std::size_t n, const Threading& threading) {
    return std::clamp<std::size_t>(n / std::max<std::size_t>(threading.minimum_share, 1), 1,
                                   std::max<std::size_t>(threading.threads, 1));
}

unsigned default_threads(int ranks_on_this_machine) {
    cpu_set_t allowed;
    const int mine = sched_getaffinity(0, sizeof allowed, &allowed) == 0 ? CPU_COUNT(&allowed) : 1;
    const int machine = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    // Ranks that were not bound apart all see the whole machine: they share it.
    const int cores = mine >= machine ? mine / std::max(1, ranks_on_this_machine) : mine;
    return static_cast<unsigned>(std::max(1, cores));
}

EvenShares::EvenShares(std::size_t n, const Threading& threading) : n(n), count(shares_for(n, threading)) {}

void for_shares_of(std::size_t n, const Threading& threading,
                   const std::function<void(std::size_t, std::size_t)>& body) {
    const EvenShares shares(n, threading);
    run_shares(shares.count, [&](std::size_t s) { body(shares.begin(s), shares.end(s)); });
}

}  // namespace sph
