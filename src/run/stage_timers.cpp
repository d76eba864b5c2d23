#include "sph/run/stage_timers.hpp"

namespace sph {

int StageTimers::add(const std::string& name) {
    names_.push_back(name);
    seconds_.push_back(0.0);
    return static_cast<int>(names_.size()) - 1;
}

}  // namespace sph
