#include "sph/io/positions_file.hpp"

#include <algorithm>
#include <numeric>

#include <fstream>
#include <stdexcept>
#include <vector>

#include "sph/io/files.hpp"
#include "sph/io/number_format.hpp"

namespace sph {

std::string positions_text(const Particles& particles) {
    const std::size_t n = particles.size();
    // In id order; ids have gaps where particles were excluded.
    std::vector<std::size_t> slot_of_id(n);
    std::iota(slot_of_id.begin(), slot_of_id.end(), std::size_t{0});
    if (!std::is_sorted(particles.id.begin(), particles.id.end())) {
        std::sort(slot_of_id.begin(), slot_of_id.end(),
                  [&particles](std::size_t a, std::size_t b) { return particles.id[a] < particles.id[b]; });
    }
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
