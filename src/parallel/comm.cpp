#include "sph/parallel/comm.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include "sph/parallel/mpi_comm.hpp"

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

bool started_by_launcher() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "SLURM_PROCID"}) {
        if (std::getenv(name) != nullptr) return true;
    }
    return false;
}

int launcher_world_size() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS"}) {
        if (const char* value = std::getenv(name)) return std::max(1, std::atoi(value));
    }
    return 1;
}

std::vector<Bytes> SerialComm::exchange_with_neighbours(std::span<const int> neighbours, const std::vector<Bytes>&) {
    if (!neighbours.empty()) throw std::logic_error("a single rank was asked to exchange with neighbours");
    return {};
}

void SerialComm::abort(int exit_code) {
    std::exit(exit_code);
}

}  // namespace sph
