// The observers of a run's VTK outputs: the energy plot, the .vtp series and frames, the last
// good state of an unstable run; and the check, before anything is written, that rank 0 can
// render what the scene asks for.

#include "sph/io/visual_outputs.hpp"

#include <cmath>
#include <cstdio>

#include <vtkRenderingOpenGLConfigure.h>
#include <vtkVersion.h>

#include "sph/io/progress.hpp"
#include "sph/render/headless_display.hpp"
#include "sph/render/movie.hpp"
#include "visual_pipeline.hpp"

namespace sph {
namespace {

namespace fs = std::filesystem;
using visuals::Statistics;
using visuals::VisualPipeline;
using visuals::Wanted;

// energy.png: a sample at every output time, drawn at the end (and, with refresh-energy-plot,
// at every frame by the snapshot series, which comes after this observer).
class EnergyPlot final : public Observer {
public:
    EnergyPlot(std::shared_ptr<VisualPipeline> pipeline, bool elastic)
        : Observer({.at_start = true, .every_output = 1}), pipeline_(std::move(pipeline)), elastic_(elastic) {}
    void observe(const RunView& run) override {
        const double elastic = elastic_ ? run.elastic_energy() : std::nan("");  // collective
        if (pipeline_) pipeline_->record(run.clock().time, run.energies(), elastic);
    }
    void finish(const RunView&) override {
        if (!pipeline_) return;
        pipeline_->submit_plot();
        pipeline_->drain();
    }
    std::string_view name() const override { return "energy.png"; }
    std::string checkpoint(const RunView&) override { return pipeline_ ? pipeline_->saved_samples() : std::string(); }
    void resume(const RunView&, const std::string& saved) override {
        if (pipeline_) pipeline_->resume_samples(saved);
    }

private:
    std::shared_ptr<VisualPipeline> pipeline_;  // null on the ranks that do not write
    bool elastic_;
};

// The .vtp series and the frames: at the start, every frame-every output times, and at the end of
// a completed run whose T is not a multiple of the frame interval.
class SnapshotSeries final : public Observer {
public:
    SnapshotSeries(const RunConfig& config, Wanted wanted, std::shared_ptr<VisualPipeline> pipeline)
        : Observer({.at_start = true, .every_output = config.scene.visuals.frame_every, .at_final_state = true}),
          config_(config),
          wanted_(wanted),
          pipeline_(std::move(pipeline)) {}

    void observe(const RunView& run) override {
        Particles all = run.gather();  // collective
        if (pipeline_) pipeline_->snapshot(std::move(all), run.clock().time);
    }
    std::string_view name() const override { return "snapshots"; }
    std::string checkpoint(const RunView&) override { return pipeline_ ? pipeline_->saved_series() : std::string(); }
    std::string checkpoint_after_failure(const RunView&) override {
        return pipeline_ ? pipeline_->saved_series_after_failure() : std::string();
    }
    void resume(const RunView&, const std::string& saved) override {
        if (pipeline_) pipeline_->resume_series(saved);
    }

    void finish(const RunView& run) override {
        if (!pipeline_) return;
        pipeline_->drain();
        if (run.interrupted()) return;  // a movie of part of a run is not asked for
        if (wanted_.stream) pipeline_->finish_movie();
        if (!wanted_.frames) return;
        // The command the user is shown is the one --movie runs.
        if (!config_.quiet) {
            end_progress_line();
            std::fprintf(stderr, "frames: %s\n", render::movie_command(config_.output_dir).c_str());
            if (const std::string note = pipeline_->out_of_range_note(); !note.empty()) {
                std::fprintf(stderr, "frames: %s\n", note.c_str());
            }
        }
        if (config_.movie) render::make_movie(config_.output_dir);
    }

private:
    const RunConfig& config_;
    Wanted wanted_;
    std::shared_ptr<VisualPipeline> pipeline_;  // null on the ranks that do not write
};

// A run that went unstable stops at its last good state: this writes it as last_good_state.vtp,
// whatever the frame settings, so that the state before the blow-up can be looked at. At the
// start it removes what an earlier run in the folder left that this one may not write again: its
// last good state and its movie (frames and .vtp files are the series' to clear).
class LastGoodState final : public Observer {
public:
    explicit LastGoodState(fs::path file) : Observer({.at_start = true}), file_(std::move(file)) {}
    void observe(const RunView& run) override {
        if (!run.writes_files()) return;
        fs::remove(file_);
        fs::remove(file_.parent_path() / "movie.mp4");
    }
    void resume(const RunView& run, const std::string&) override { observe(run); }
    void finish(const RunView& run) override {
        if (!run.went_unstable()) return;
        const Particles all = run.gather();  // collective
        if (run.writes_files()) render::write_vtp(all, run.clock().time, file_);
    }

private:
    fs::path file_;
};

class VtkVisualOutputs final : public VisualOutputs {
public:
    VtkVisualOutputs(const RunConfig& config, Wanted wanted, std::unique_ptr<render::HeadlessDisplay> display,
                     bool writes_files)
        : config_(config), wanted_(wanted), writes_files_(writes_files), display_(std::move(display)) {}

    void add_observers(Observers& observers) override {
        observers.push_back(std::make_unique<LastGoodState>(config_.output_dir / "last_good_state.vtp"));
        const bool snapshots = wanted_.frames || wanted_.vtp || wanted_.stream;
        if (!snapshots && !wanted_.plot) return;
        if (writes_files_) {
            pipeline_ = std::make_shared<VisualPipeline>(config_, wanted_);
            pipeline_->when_falling_behind(std::move(falling_behind_));
        }
        // The plot's sample of a moment is recorded before that moment's snapshot, which may redraw it.
        if (wanted_.plot) {
            observers.push_back(std::make_unique<EnergyPlot>(pipeline_, config_.scene.visuals.plot_elastic_energy));
        }
        if (snapshots) observers.push_back(std::make_unique<SnapshotSeries>(config_, wanted_, pipeline_));
    }

    void when_output_falls_behind(std::function<void()> act) override { falling_behind_ = std::move(act); }

    std::string render_mode() const override {
        if (!wanted_.renders()) return wanted_.plot ? "cpu (the energy plot alone)" : "none (nothing to render)";
        return display_ ? display_->mode() : "on rank 0";
    }

    std::vector<std::pair<std::string, double>> statistics() const override {
        const Statistics s = pipeline_ ? pipeline_->statistics() : Statistics{};
        const auto per = [](double seconds, long count) { return count > 0 ? seconds / count : 0.0; };
        return {{"frames", s.frames},
                {"vtp_files", s.vtp_files},
                {"energy_plots", s.plots},
                {"encoder_threads", static_cast<double>(s.encoders)},
                {"seconds_per_frame_render", per(s.render_seconds, s.frames)},
                {"seconds_per_frame_readback", per(s.readback_seconds, s.frames)},
                {"seconds_per_frame_encode", per(s.encode_seconds, s.frames)},
                {"seconds_per_frame_png_write", per(s.png_write_seconds, s.frames)},
                {"seconds_per_vtp", per(s.vtp_seconds, s.vtp_files)},
                {"seconds_per_energy_plot", per(s.plot_seconds, s.plots)},
                {"seconds_waiting_for_output", s.waiting_seconds},
                {"colour_range_low", s.colour_range[0]},
                {"colour_range_high", s.colour_range[1]},
                {"frames_out_of_colour_range", static_cast<double>(s.frames_out_of_range)},
                {"most_particles_below_colour_range", static_cast<double>(s.values_seen.below)},
                {"most_particles_above_colour_range", static_cast<double>(s.values_seen.above)},
                {"lowest_colour_value", std::isfinite(s.values_seen.lowest) ? s.values_seen.lowest : 0.0},
                {"highest_colour_value", std::isfinite(s.values_seen.highest) ? s.values_seen.highest : 0.0},
                {"xvfb_pid", display_ ? static_cast<double>(display_->server()) : 0.0}};
    }

private:
    RunConfig config_;
    Wanted wanted_;
    bool writes_files_;
    std::unique_ptr<render::HeadlessDisplay> display_;
    std::function<void()> falling_behind_;
    std::shared_ptr<VisualPipeline> pipeline_;  // after the display: goes first
};

}  // namespace

std::unique_ptr<VisualOutputs> prepare_visual_outputs(const RunConfig& config, Comm& comm) {
    const Scene& scene = config.scene;
    Wanted wanted{scene.visuals.snapshots() && scene.outputs.has(Output::frames),
                  scene.visuals.snapshots() && scene.outputs.has(Output::vtp), scene.outputs.has(Output::energy_plot),
                  config.movie};
    if (wanted.movie && !scene.visuals.snapshots()) {
        throw ConfigError("--movie: the movie is made of frames: pass --frame-every K");
    }
    // Without PNG frames the movie is made as the run goes, which a restart could not continue.
    wanted.stream = wanted.movie && !wanted.frames;
    if (wanted.stream && !config.restart.empty()) {
        throw ConfigError(
            "--movie with no frames in outputs makes the movie as the run goes, which --restart "
            "cannot continue: keep frames in outputs to make the movie of the whole run at its end");
    }
    // Only frames need a display: the energy plot is drawn on the CPU.
    std::unique_ptr<render::HeadlessDisplay> display;
    std::string failure;
    if (comm.rank() == 0 && wanted.renders()) {
        try {
            display = render::HeadlessDisplay::prepare(scene.visuals.width, scene.visuals.height);
        } catch (const CannotRender& error) {
            failure = error.what();
        }
    }
    // Known before the first step rather than after the last.
    if (comm.rank() == 0 && wanted.movie && failure.empty() && render::find_program("ffmpeg").empty()) {
        failure = "--movie: ffmpeg is not on the PATH (install the ffmpeg package)";
    }
    // Every rank learns whether rank 0 can render, before anything is written.
    if (comm.size() == 1 ? !failure.empty() : comm.any(!failure.empty())) throw CannotRender(failure);
    return std::make_unique<VtkVisualOutputs>(config, wanted, std::move(display), comm.rank() == 0);
}

std::string visual_outputs_build() {
#ifdef VTK_OPENGL_HAS_OSMESA
    const char* how = "rendering with OSMesa, no display needed";
#else
    const char* how = "rendering through X (a private Xvfb when there is no display)";
#endif
    return std::string("VTK ") + vtkVersion::GetVTKVersion() + ", " + how;
}

bool display_lost_during_run() {
    return render::display_was_lost();
}

}  // namespace sph
