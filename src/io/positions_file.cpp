#include "sph/io/positions_file.hpp"

#include <fstream>
#include <stdexcept>
#include <vector>

#include "sph/io/files.hpp"
#include "sph/io/number_format.hpp"

namespace sph {

std::string positions_text(const Particles& particles) {
    const std::size_t n = particles.size();
    std::vector<std::size_t> slot_of_id(n);
    for (std::size_t k = 0; k < n; ++k) slot_of_id.at(static_cast<std::size_t>(particles.id[k])) = k;
    std::string text;
    text.reserve(n * 48);
    for (const std::size_t k : slot_of_id) {
        append_number(text, particles.x[k]);
        text += ' ';
        append_number(text, particles.y[k]);
        text += '\n';
    }
    return text;
}

void PositionsFile::finish(const RunView& run) {
    const Particles all = run.gather();  // collective: every rank takes part
    if (!run.writes_files()) return;
    write_atomically(path_, positions_text(all));
}

}  // namespace sph
