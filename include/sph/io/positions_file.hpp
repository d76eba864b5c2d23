#pragma once

#include <filesystem>

#include "sph/run/observer.hpp"

namespace sph {

/// output.txt (model.md): the final positions, `x y` per line, in particle id order, 17 digits.
class PositionsFile final : public Observer {
public:
    explicit PositionsFile(std::filesystem::path file) : Observer({}), path_(std::move(file)) {}
    void finish(const RunView& run) override;

private:
    std::filesystem::path path_;
};

/// The text of output.txt for the given particles (ids 0 .. n-1, any order).
std::string positions_text(const Particles& particles);

}  // namespace sph
