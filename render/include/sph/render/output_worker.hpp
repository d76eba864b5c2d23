#pragma once
// Threads of their own for rendering and file writing on rank 0, so that the ranks keep stepping:
// one for everything VTK renders (its GL context lives on one thread), a pool for the encoding
// and writing of frames. At most `capacity` jobs are in flight: a snapshot taken while the
// workers are that far behind waits, and that wait is what the solver loses to output.

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sph::render {

class OutputWorker {
public:
    using Job = std::function<void()>;
    /// `threads` run the jobs, in the order they were queued when there is one.
    explicit OutputWorker(std::size_t capacity = 2, std::size_t threads = 1);
    /// Stops after the queued jobs; a failure not yet reported is dropped (finish reports it).
    ~OutputWorker();
    OutputWorker(const OutputWorker&) = delete;
    OutputWorker& operator=(const OutputWorker&) = delete;

    /// Queues `job`, waiting while `capacity` jobs are in flight; returns whether it had to wait.
    /// Rethrows a failure of an earlier job, after which no more jobs run.
    bool submit(Job job);
    /// Waits until every queued job has run; rethrows the first failure.
    void finish();
    /// Waits until no job is queued or running (after a failure the rest are skipped); no rethrow.
    void settle();

private:
    void run();
    void stop();

    std::size_t capacity_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<Job> queue_;
    std::size_t in_flight_ = 0;  // queued plus running
    bool stopping_ = false;
    std::exception_ptr failure_;
    std::vector<std::thread> threads_;  // last: start once everything they use exists
};

}  // namespace sph::render
