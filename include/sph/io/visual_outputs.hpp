#pragma once
// Frames, the .vtp series and the energy plot need VTK, so they live in render/ (the sph_render
// library). The core only declares how main asks for them; a build without VTK links
// src/no_visual_outputs.cpp instead, which refuses what it cannot do.

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sph/io/run_config.hpp"
#include "sph/run/observer.hpp"

namespace sph {

/// Rendering is impossible here (no display and no way to make one): the message says what to
/// install, or to pass --frame-every 0.
class CannotRender : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class VisualOutputs {
public:
    virtual ~VisualOutputs() = default;
    /// Appends the observers that write frames, .vtp files and the energy plot.
    virtual void add_observers(Observers& observers) = 0;
    /// How this run renders: "none", "osmesa", "x display :0", "xvfb :10", ...
    virtual std::string render_mode() const = 0;
    /// Figures for run.json, read after the run (seconds, counts), in a stable order.
    virtual std::vector<std::pair<std::string, double>> statistics() const = 0;
    /// `act` runs once, on the solver's thread between steps, the first time a snapshot has to
    /// wait for the output of earlier ones (once the first is out: before, the render thread is
    /// still setting up). Before add_observers.
    virtual void when_output_falls_behind(std::function<void()> act) { (void)act; }
};

/// Checks that this build and machine can give what `config` asks for and prepares headless
/// rendering on rank 0 (a private virtual X server when there is no display), so that nothing
/// about rendering can fail after the first step. Collective. Throws ConfigError when the build
/// lacks what was asked (no VTK), CannotRender when there is no way to render.
std::unique_ptr<VisualOutputs> prepare_visual_outputs(const RunConfig& config, Comm& comm);

/// What this build renders with, in a few words ("VTK 9.1.0, rendering through X ..."), or that it
/// has no VTK.
std::string visual_outputs_build();

/// Whether the X server of the frames went away during the run. The process must then end with
/// _exit once its files are closed: the GL library's exit handlers would wait for the server
/// forever.
bool display_lost_during_run();

}  // namespace sph
