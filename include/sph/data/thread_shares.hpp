#pragma once
// Work shared among the threads of one rank. A share's work is fixed by its index alone, never by
// which thread is free first, so that results cannot depend on the number of threads or on timing:
// each share writes only its own part of an array, or a partial result that is merged in share
// order by an operation whose result does not depend on the order (max, exact sums).

#include <cstddef>
#include <functional>

namespace sph {

/// Runs body(s) for every share s < shares, share 0 on the calling thread and each other on a
/// thread of its own, and returns when all are done.
/// Rethrows the exception of the lowest-numbered share that threw, if any. A call from inside a
/// share, and the shares for which the system would start no thread, run on the calling thread.
void run_shares(std::size_t shares, const std::function<void(std::size_t)>& body);

/// How a rank shares its work: up to `threads` threads, none given fewer than `minimum_share`
/// items. A call costs about 2 us more on two threads than half its work (measured with kicks of
/// 102,400 particles: 16.5 us against 29 us on one); a kick of 4096 particles is a few
/// microseconds, so smaller shares would gain little or lose. Tests lower the minimum to make many
/// shares of small scenes.
struct Threading {
    std::size_t threads = 1;
    std::size_t minimum_share = 4096;
};

/// How many shares `threading` makes of n items: 1 to `threads`.
std::size_t shares_for(std::size_t n, const Threading& threading);

/// [0, n) in `count` contiguous shares of nearly equal size, as many as `threading` allows.
struct EvenShares {
    EvenShares(std::size_t n, const Threading& threading);
    std::size_t begin(std::size_t s) const { return n * s / count; }
    std::size_t end(std::size_t s) const { return n * (s + 1) / count; }
    std::size_t n, count;
};

/// The threads a rank's step runs on when --threads is not given: the cores it may run on, shared
/// with the other ranks on the machine when they are not bound to cores of their own.
unsigned default_threads(int ranks_on_this_machine);

/// Runs body(begin, end) on the even shares of [0, n), each on its own thread.
void for_shares_of(std::size_t n, const Threading& threading,
                   const std::function<void(std::size_t, std::size_t)>& body);

}  // namespace sph
