#include "sph/parallel/comm.hpp"

#include <cstdlib>

namespace sph {

void sum_all(Comm& comm, std::initializer_list<ExactSum*> sums) {
    if (comm.size() == 1) return;
    // Limbs of every accumulator, then one flag each for non-finite terms.
    std::vector<std::int64_t> packed;
    packed.reserve(sums.size() * (ExactSum::limb_count + 1));
    for (const ExactSum* sum : sums) {
        const auto limbs = sum->limbs();
        packed.insert(packed.end(), limbs.begin(), limbs.end());
        packed.push_back(sum->saw_non_finite() ? 1 : 0);
    }
    comm.sum_all(packed);
    auto at = packed.begin();
    for (ExactSum* sum : sums) {
        ExactSum::Limbs limbs;
        std::copy(at, at + ExactSum::limb_count, limbs.begin());
        at += ExactSum::limb_count;
        *sum = ExactSum::from_raw(limbs, *at++ != 0);
    }
}

void SerialComm::abort(int exit_code) {
    std::exit(exit_code);
}

}  // namespace sph
