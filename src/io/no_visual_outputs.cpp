// The VTK outputs of a build without VTK (-DSPH_WITH_VTK=OFF): refuse what needs them.

#include <cstdio>

#include "sph/io/visual_outputs.hpp"

namespace sph {
namespace {

class WithoutVtk final : public VisualOutputs {
public:
    void add_observers(Observers&) override {}
    std::string render_mode() const override { return "none (built without VTK)"; }
    std::vector<std::pair<std::string, double>> statistics() const override { return {}; }
};

}  // namespace

std::unique_ptr<VisualOutputs> prepare_visual_outputs(const RunConfig& config, Comm& comm) {
    const Scene& scene = config.scene;
    if (scene.visuals.snapshots() && (scene.outputs.has(Output::frames) || scene.outputs.has(Output::vtp))) {
        throw ConfigError(
            "--frame-every " + std::to_string(scene.visuals.frame_every) +
            ": frames and .vtp files need a build with VTK (cmake -DSPH_WITH_VTK=ON); pass --frame-every 0");
    }
    if (config.movie) throw ConfigError("--movie: the movie is made of frames, which need a build with VTK");
    // The energy plot is on by default, so a build without VTK skips it with a word, not an error.
    if (scene.outputs.has(Output::energy_plot) && comm.rank() == 0 && !config.quiet) {
        std::fprintf(stderr, "sph-vis: energy.png skipped: this build has no VTK\n");
    }
    return std::make_unique<WithoutVtk>();
}

std::string visual_outputs_build() {
    return "no VTK (built without it: no frames, .vtp files or plot)";
}

bool display_lost_during_run() {
    return false;
}

}  // namespace sph
