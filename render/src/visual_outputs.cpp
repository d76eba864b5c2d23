// The VTK outputs of a run: .vtp series, PNG frames and the energy plot, written on rank 0 by a
// thread of their own while the ranks keep stepping.

#include "sph/io/visual_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <regex>

#include "sph/io/byte_codec.hpp"
#include "sph/io/text.hpp"
#include "sph/model/integrator.hpp"
#include "sph/render/energy_plot.hpp"
#include "sph/render/frame_renderer.hpp"
#include "sph/render/headless_display.hpp"
#include "sph/render/movie.hpp"
#include "sph/render/output_worker.hpp"
#include "sph/render/vtp_series.hpp"

namespace sph {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string numbered(const char* stem, long number, const char* extension) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06ld.%s", stem, number, extension);
    return name;
}

// The colour range of the run when the scene gives none, from its scales: the speed of a free
// fall from the highest particle, and the compression that speed causes at sound speed sqrt(k).
std::array<double, 2> default_range(const Scene& scene, const Particles& initial) {
    const ModelParams& p = scene.params;
    const double g = scene.terms.has(Term::gravity) ? p.g : 0.0;
    double fall = 0.0, fastest = 0.0;
    for (std::size_t i = 0; i < initial.size(); ++i) {
        fall = std::max(fall, fall_height(scene.box, p.h, g, initial.y[i]));
        fastest = std::max(fastest, std::hypot(initial.vx[i], initial.vy[i]));
    }
    const double speed = std::sqrt(2 * std::abs(g) * fall) + fastest;
    const double compression = p.k > 0 ? std::clamp(speed / std::sqrt(p.k), 0.01, 0.5) : 0.05;
    switch (scene.visuals.color_by) {
        case ColorField::speed:
            return {0.0, speed > 0 ? speed : 1.0};
        case ColorField::density:
            return {p.rho0 * (1 - compression), p.rho0 * (1 + 2 * compression)};
        case ColorField::pressure:
            return {-p.k * p.rho0 * compression, 2 * p.k * p.rho0 * compression};
    }
    return {0.0, 1.0};
}

// What the worker measured, read once the worker has finished.
struct Statistics {
    long frames = 0, vtp_files = 0, plots = 0;
    double render_seconds = 0, png_seconds = 0, vtp_seconds = 0, plot_seconds = 0;
    double waiting_seconds = 0;  ///< the solver's wait for the worker (on the ranks' side)
    long whole_frames = 0;       ///< snapshots numbered below it are written whole
};

struct Wanted {
    bool frames, vtp, plot, movie;
};

// What the visual observers share on rank 0: the thread that owns every VTK object and writes the
// files, at most two snapshots in flight, and what it measured.
class VisualPipeline {
public:
    VisualPipeline(const RunConfig& config, Wanted wanted)
        : config_(config), wanted_(wanted), pvd_(config.output_dir / "particles.pvd") {
        if (wanted_.frames) fs::create_directories(config_.output_dir / "frames");
        if (wanted_.vtp) fs::create_directories(config_.output_dir / "vtp");
        worker_ = std::make_unique<render::OutputWorker>(2);
    }

    ~VisualPipeline() {
        // A window on an X server that went away cannot be closed (Xlib would wait for the
        // server forever): it is left to the end of the process.
        if (render::display_was_lost()) (void)renderer_.release();
        // The frame pipeline holds a GL context made on the worker: release it there too.
        try {
            worker_->submit([this] { renderer_.reset(); });
        } catch (...) {  // the worker failed earlier; the renderer then goes with this object
        }
    }
    VisualPipeline(const VisualPipeline&) = delete;
    VisualPipeline& operator=(const VisualPipeline&) = delete;

    // Read while the worker runs (run.json is written at the start and at every checkpoint).
    Statistics statistics() const {
        const std::lock_guard<std::mutex> lock(statistics_mutex_);
        return statistics_;
    }

    void record(double time, const Energies& e) { samples_.push_back({time, e.kinetic, e.potential, e.total}); }

    // A .vtp file and a frame of the gathered particles, and the energy plot so far when the scene
    // redraws it at every frame.
    void snapshot(Particles all, double time) {
        if (!series_cleared_) clear_series_from(frame_);
        if (frame_ == 0) {
            const Scene& scene = config_.scene;
            style_ = {scene.visuals.color_by, scene.visuals.color_range, scene.visuals.width, scene.visuals.height,
                      scene.params.h,         valid_utf8(scene.name),    scene.box};
            if (style_.range[0] == style_.range[1]) style_.range = default_range(scene, all);
        }
        auto samples =
            config_.scene.visuals.refresh_energy_plot && wanted_.plot ? samples_ : std::vector<render::EnergySample>{};
        submit([this, all = std::move(all), time, frame = frame_++, samples = std::move(samples)] {
            write(all, time, frame);
            if (!samples.empty()) plot(samples);
        });
    }

    void submit_plot() {
        submit([this, samples = samples_] { plot(samples); });
    }

    // What the series needs to continue after a restart: the next frame's number, the colour
    // range (from the initial state unless the scene gives one) and the .pvd's entries.
    std::string saved_series() {
        drain();  // every file of the series so far is whole before a checkpoint counts on it
        return series_up_to(frame_);
    }
    // After a failure (a lost display, a failed write): the series as far as it is whole, which
    // a restart continues with the next frame numbers from its checkpoint's state on.
    std::string saved_series_after_failure() {
        worker_->settle();
        return series_up_to(statistics().whole_frames);
    }
    void resume_series(const std::string& saved) {
        if (saved.empty()) return;  // no series then: this one starts at the restart
        ByteReader in(saved);
        frame_ = static_cast<long>(in.i64());
        count([&](Statistics& s) { s.whole_frames = frame_; });
        const Scene& scene = config_.scene;
        style_ = {scene.visuals.color_by, {in.f64(), in.f64()}, scene.visuals.width, scene.visuals.height,
                  scene.params.h,         valid_utf8(scene.name), scene.box};
        render::PvdCollection::Entries entries(in.u64());
        for (auto& [time, file] : entries) {
            time = in.f64();
            file = in.text();
        }
        if (wanted_.vtp) pvd_.restore(std::move(entries));
        clear_series_from(frame_);
    }
    std::string saved_samples() const {
        ByteWriter out;
        out.u64(samples_.size());
        for (const auto& s : samples_) {
            for (const double v : {s.time, s.kinetic, s.potential, s.total}) out.f64(v);
        }
        return out.take();
    }
    void resume_samples(const std::string& saved) {
        if (saved.empty()) return;
        ByteReader in(saved);
        samples_.resize(in.u64());
        for (auto& s : samples_) s = {in.f64(), in.f64(), in.f64(), in.f64()};
    }

    // Waits until every file is written; rethrows the worker's first failure.
    void drain() {
        const auto start = Clock::now();
        worker_->finish();
        count([&](Statistics& s) { s.waiting_seconds += seconds_since(start); });
    }

private:
    // The next frame's number, the colour range and the .pvd's entries of the frames before `next`.
    std::string series_up_to(long next) const {
        ByteWriter out;
        out.i64(next);
        out.f64(style_.range[0]);
        out.f64(style_.range[1]);
        const auto& entries = pvd_.entries();
        const std::size_t kept = std::min(entries.size(), static_cast<std::size_t>(next));
        out.u64(kept);
        for (std::size_t k = 0; k < kept; ++k) {
            out.f64(entries[k].first);
            out.text(entries[k].second);
        }
        return out.take();
    }

    // Frames and .vtp files numbered from `first` on are an earlier run's (or came after the
    // checkpoint a run continues from): they would join this run's series.
    void clear_series_from(long first) {
        const auto clear = [first](const fs::path& dir, const std::regex& pattern) {
            if (!fs::is_directory(dir)) return;
            for (const auto& entry : fs::directory_iterator(dir)) {
                std::smatch match;
                const std::string name = entry.path().filename().string();
                if (std::regex_match(name, match, pattern) && std::stol(match[1]) >= first) fs::remove(entry.path());
            }
        };
        if (wanted_.frames) clear(config_.output_dir / "frames", std::regex(R"(frame_(\d{6})\.png(\.partial)?)"));
        if (wanted_.vtp) clear(config_.output_dir / "vtp", std::regex(R"(particles_(\d{6})\.vtp(\.partial)?)"));
        series_cleared_ = true;
    }

    void submit(render::OutputWorker::Job job) {
        const auto start = Clock::now();
        worker_->submit(std::move(job));
        count([&](Statistics& s) { s.waiting_seconds += seconds_since(start); });
    }

    // On the worker thread: the only thread that touches VTK.
    void write(const Particles& all, double time, long frame) {
        if (wanted_.vtp) {
            const auto start = Clock::now();
            const std::string name = numbered("particles", frame, "vtp");
            render::write_vtp(all, config_.output_dir / "vtp" / name);
            pvd_.add(time, "vtp/" + name);
            count([&](Statistics& s) {
                s.vtp_seconds += seconds_since(start);
                ++s.vtp_files;
            });
        }
        if (wanted_.frames) {
            if (!renderer_) renderer_ = std::make_unique<render::FrameRenderer>(style_);
            auto start = Clock::now();
            renderer_->render(all, time);
            count([&](Statistics& s) { s.render_seconds += seconds_since(start); });
            start = Clock::now();
            renderer_->write_png(config_.output_dir / "frames" / numbered("frame", frame, "png"));
            count([&](Statistics& s) {
                s.png_seconds += seconds_since(start);
                ++s.frames;
            });
        }
        count([&](Statistics& s) { s.whole_frames = frame + 1; });
    }

    void plot(const std::vector<render::EnergySample>& samples) {
        if (samples.size() < 2) return;  // a curve needs two points (a run of T = 0 has one)
        const auto start = Clock::now();
        render::draw_energy_plot(samples, valid_utf8(config_.scene.name), config_.scene.visuals.width,
                                 config_.scene.visuals.height,
                                 config_.output_dir / "energy.png");
        count([&](Statistics& s) {
            s.plot_seconds += seconds_since(start);
            ++s.plots;
        });
    }

    const RunConfig& config_;
    Wanted wanted_;
    template <typename Change>
    void count(Change&& change) {
        const std::lock_guard<std::mutex> lock(statistics_mutex_);
        change(statistics_);
    }
    mutable std::mutex statistics_mutex_;
    Statistics statistics_;
    render::PvdCollection pvd_;
    render::FrameStyle style_;
    std::vector<render::EnergySample> samples_;
    long frame_ = 0;
    bool series_cleared_ = false;
    std::unique_ptr<render::FrameRenderer> renderer_;
    std::unique_ptr<render::OutputWorker> worker_;  // last: joined first, while the rest still exists
};

// energy.png: a sample at every output time, drawn at the end (and, with refresh-energy-plot,
// at every frame by the snapshot series, which comes after this observer).
class EnergyPlot final : public Observer {
public:
    explicit EnergyPlot(std::shared_ptr<VisualPipeline> pipeline)
        : Observer({.at_start = true, .every_output = 1}), pipeline_(std::move(pipeline)) {}
    void observe(const RunView& run) override {
        if (pipeline_) pipeline_->record(run.clock().time, run.energies());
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
        if (!wanted_.frames || run.interrupted()) return;  // a movie of part of a run is not asked for
        // The command the user is shown is the one --movie runs.
        if (!config_.quiet) std::fprintf(stderr, "frames: %s\n", render::movie_command(config_.output_dir).c_str());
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
        if (run.writes_files()) render::write_vtp(all, file_);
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
        const bool snapshots = wanted_.frames || wanted_.vtp;
        if (!snapshots && !wanted_.plot) return;
        if (writes_files_) pipeline_ = std::make_shared<VisualPipeline>(config_, wanted_);
        // The plot's sample of a moment is recorded before that moment's snapshot, which may redraw it.
        if (wanted_.plot) observers.push_back(std::make_unique<EnergyPlot>(pipeline_));
        if (snapshots) observers.push_back(std::make_unique<SnapshotSeries>(config_, wanted_, pipeline_));
    }

    std::string render_mode() const override {
        if (!wanted_.frames && !wanted_.plot) return "none (nothing to render)";
        return display_ ? display_->mode() : "on rank 0";
    }

    std::vector<std::pair<std::string, double>> statistics() const override {
        const Statistics s = pipeline_ ? pipeline_->statistics() : Statistics{};
        const auto per = [](double seconds, long count) { return count > 0 ? seconds / count : 0.0; };
        return {{"frames", s.frames},
                {"vtp_files", s.vtp_files},
                {"energy_plots", s.plots},
                {"seconds_per_frame_render", per(s.render_seconds, s.frames)},
                {"seconds_per_frame_png", per(s.png_seconds, s.frames)},
                {"seconds_per_vtp", per(s.vtp_seconds, s.vtp_files)},
                {"seconds_per_energy_plot", per(s.plot_seconds, s.plots)},
                {"seconds_waiting_for_output", s.waiting_seconds},
                {"xvfb_pid", display_ ? static_cast<double>(display_->server()) : 0.0}};
    }

private:
    RunConfig config_;
    Wanted wanted_;
    bool writes_files_;
    std::unique_ptr<render::HeadlessDisplay> display_;
    std::shared_ptr<VisualPipeline> pipeline_;  // after the display: goes first
};

}  // namespace

std::unique_ptr<VisualOutputs> prepare_visual_outputs(const RunConfig& config, Comm& comm) {
    const Scene& scene = config.scene;
    Wanted wanted{scene.visuals.snapshots() && scene.outputs.has(Output::frames), scene.visuals.snapshots() && scene.outputs.has(Output::vtp),
                  scene.outputs.has(Output::energy_plot), config.movie};
    if (wanted.movie && !wanted.frames) {
        throw ConfigError("--movie: the movie is made of frames: pass --frame-every K (and keep frames in outputs)");
    }
    std::unique_ptr<render::HeadlessDisplay> display;
    std::string failure;
    if (comm.rank() == 0 && (wanted.frames || wanted.plot)) {
        try {
            display = render::HeadlessDisplay::prepare(scene.visuals.width, scene.visuals.height);
        } catch (const CannotRender& error) {
            // The energy plot is on by default: without a way to render, skip it with a word.
            if (wanted.frames)
                failure = error.what();
            else if (!config.quiet)
                std::fprintf(stderr, "sph-vis: energy.png skipped: %s\n", error.what());
            wanted.plot = false;
        }
    }
    // Every rank learns whether rank 0 can render, before anything is written.
    if (comm.size() == 1 ? !failure.empty() : comm.any(!failure.empty())) throw CannotRender(failure);
    return std::make_unique<VtkVisualOutputs>(config, wanted, std::move(display), comm.rank() == 0);
}

bool display_lost_during_run() {
    return render::display_was_lost();
}

}  // namespace sph
