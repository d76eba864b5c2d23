#pragma once
// Numbered items that arrive in any order (encoder threads finish as they finish), released in
// number order: each once every number below it has been released.

#include <map>
#include <utility>

namespace sph::visuals {

template <typename Item>
class InFrameOrder {
public:
    /// Release, in order, every waiting item the arrival of `number` completes.
    template <typename Release>
    void arrive(long number, Item item, Release&& release) {
        waiting_.emplace(number, std::move(item));
        while (!waiting_.empty() && waiting_.begin()->first == next_) {
            release(waiting_.begin()->second);
            waiting_.erase(waiting_.begin());
            ++next_;
        }
    }
    /// Every number below it has been released.
    long next() const { return next_; }
    /// A restart continues a series: nothing waits, the next number is `next`.
    void continue_at(long next) {
        waiting_.clear();
        next_ = next;
    }

private:
    std::map<long, Item> waiting_;
    long next_ = 0;
};

}  // namespace sph::visuals
