#include "sph/io/positions_file.hpp"

#include <algorithm>
#include <numeric>

#include <fstream>
#include <stdexcept>
#include <vector>

#include "sph/io/files.hpp"
#include "sph/io/number_format.hpp"

namespace sph {

std::vector<std::string> positions_text(const Particles& particles, const Threading& threading) {
    const std::size_t n = particles.size();
    // In id order; ids have gaps where particles were excluded.
    std::vector<std::size_t> slot_of_id(n);
    std::iota(slot_of_id.begin(), slot_of_id.end(), std::size_t{0});
    if (!std::is_sorted(particles.id.begin(), particles.id.end())) {
        std::sort(slot_of_id.begin(), slot_of_id.end(),
                  [&particles](std::size_t a, std::size_t b) { return particles.id[a] < particles.id[b]; });
    }
    const EvenShares shares(n, threading);
    std::vector<std::string> pieces(shares.count);
    run_shares(shares.count, [&](std::size_t s) {
        std::string& text = pieces[s];
        text.reserve((shares.end(s) - shares.begin(s)) * 48);
        for (std::size_t line = shares.begin(s); line < shares.end(s); ++line) {
            const std::size_t k = slot_of_id[line];
            append_number(text, particles.x[k]);
            text += ' ';
            append_number(text, particles.y[k]);
            text += '\n';
        }
    });
    return pieces;
}

void PositionsFile::finish(const RunView& run) {
    const Particles all = run.gather();  // collective: every rank takes part
    if (!run.writes_files()) return;
    write_atomically(path_, positions_text(all, run.threading()));
}

}  // namespace sph
