#include "sph/render/output_worker.hpp"

namespace sph::render {

OutputWorker::OutputWorker(std::size_t capacity, std::size_t threads) : capacity_(capacity) {
    try {
        for (std::size_t t = 0; t < threads; ++t) threads_.emplace_back([this] { run(); });
    } catch (...) {  // no destructor runs: stop the threads that started
        stop();
        throw;
    }
}

OutputWorker::~OutputWorker() {
    stop();
}

void OutputWorker::stop() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    changed_.notify_all();
    for (std::thread& thread : threads_) thread.join();
}

bool OutputWorker::submit(Job job) {
    std::unique_lock lock(mutex_);
    const bool full = in_flight_ >= capacity_;
    changed_.wait(lock, [this] { return in_flight_ < capacity_ || failure_; });
    if (failure_) std::rethrow_exception(failure_);
    queue_.push_back(std::move(job));
    ++in_flight_;
    changed_.notify_all();
    return full;
}

void OutputWorker::finish() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return in_flight_ == 0 || failure_; });
    if (failure_) std::rethrow_exception(failure_);
}

void OutputWorker::settle() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return in_flight_ == 0; });
}

void OutputWorker::run() {
    std::unique_lock lock(mutex_);
    for (;;) {
        changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping, nothing left
        Job job = std::move(queue_.front());
        queue_.pop_front();
        if (!failure_) {
            lock.unlock();
            std::exception_ptr failed;
            try {
                job();
            } catch (...) {
                failed = std::current_exception();
            }
            lock.lock();
            if (failed && !failure_) failure_ = failed;
        }
        --in_flight_;
        changed_.notify_all();
    }
}

}  // namespace sph::render
