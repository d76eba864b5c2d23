#include "sph/io/energy_log.hpp"

#include <stdexcept>

#include "sph/io/number_format.hpp"

namespace sph {

EnergyLog::EnergyLog(std::filesystem::path file) : path_(std::move(file)) {}

void EnergyLog::start(const Simulation& simulation) {
    if (simulation.comm().rank() != 0) return;
    file_.open(path_, std::ios::out | std::ios::trunc);
    if (!file_) throw std::runtime_error(path_.string() + ": cannot be written");
    append(simulation);
}

void EnergyLog::after_step(const Simulation& simulation) {
    // One line per output time: every step in fixed mode, every dt of simulated time in adaptive.
    if (simulation.comm().rank() != 0 || !simulation.at_sample()) return;
    append(simulation);
    if (pending_.size() > (1u << 16)) flush();
}

void EnergyLog::finish(const Simulation& simulation) {
    if (simulation.comm().rank() != 0) return;
    flush();
    file_.close();
    if (!file_) throw std::runtime_error(path_.string() + ": write failed");
}

void EnergyLog::append(const Simulation& simulation) {
    const Energies& e = simulation.energies();
    append_number(pending_, simulation.time());
    for (const double value : {e.kinetic, e.potential, e.total}) {
        pending_ += ' ';
        append_number(pending_, value);
    }
    pending_ += '\n';
}

void EnergyLog::flush() {
    file_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    file_.flush();
    if (!file_) throw std::runtime_error(path_.string() + ": write failed");
    pending_.clear();
}

}  // namespace sph
