#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sph/run/observer.hpp"

namespace sph {

/// output.txt (model.md): the final positions, `x y` per line, in particle id order, shortest exact form.
class PositionsFile final : public Observer {
public:
    explicit PositionsFile(std::filesystem::path file) : Observer({}), path_(std::move(file)) {}
    void finish(const RunView& run) override;

private:
    std::filesystem::path path_;
};

/// The text of output.txt for the given particles (any order): their positions in id order, in
/// pieces that follow each other, one for each share of the lines, written by `threading`'s
/// threads (at 10^6 particles formatting is most of the final write).
std::vector<std::string> positions_text(const Particles& particles, const Threading& threading = {});

}  // namespace sph
