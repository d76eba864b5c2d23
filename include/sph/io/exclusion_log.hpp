#pragma once

#include <filesystem>
#include <string>

#include "sph/io/line_file.hpp"
#include "sph/run/observer.hpp"

namespace sph {

/// excluded.txt, with the scene key exclude: a line `step t id x y vx vy` for every particle a
/// step removed for leaving the box, as it left, in id order within the step.
class ExclusionLog final : public Observer {
public:
    explicit ExclusionLog(std::filesystem::path file) : Observer({.at_start = true, .every_step = 1}), file_(std::move(file)) {}
    void observe(const RunView& run) override;
    void finish(const RunView& run) override;
    std::string_view name() const override { return "excluded.txt"; }
    std::string checkpoint(const RunView& run) override;
    void resume(const RunView& run, const std::string& saved) override;

private:
    LineFile file_;
};

}  // namespace sph
