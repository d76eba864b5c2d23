// The VTK outputs of a run: .vtp series, PNG frames and the energy plot, written on rank 0 by a
// thread of their own while the ranks keep stepping.

#include "sph/io/visual_outputs.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "sph/model/integrator.hpp"
#include "sph/render/energy_plot.hpp"
#include "sph/render/frame_renderer.hpp"
#include "sph/render/headless_display.hpp"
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

// Files a previous run left in the same folder would join this run's series: remove them.
void remove_old_series(const fs::path& dir, const std::regex& pattern) {
    if (!fs::is_directory(dir)) return;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (std::regex_match(entry.path().filename().string(), pattern)) fs::remove(entry.path());
    }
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

int run_program(const std::vector<std::string>& args) {
    const pid_t child = fork();
    if (child < 0) return -1;
    if (child == 0) {
        std::vector<char*> argv;
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execvp(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    waitpid(child, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// What the worker measured, read once the worker has finished.
struct Statistics {
    long frames = 0, vtp_files = 0, plots = 0;
    double render_seconds = 0, png_seconds = 0, vtp_seconds = 0, plot_seconds = 0;
};

struct Wanted {
    bool frames, vtp, plot, movie;
};

class SnapshotObserver final : public Observer {
public:
    SnapshotObserver(const RunConfig& config, Wanted wanted, Simulation& simulation,
                     std::shared_ptr<Statistics> statistics)
        : config_(config),
          wanted_(wanted),
          statistics_(std::move(statistics)),
          wait_stage_(simulation.timers().add("wait for output")),
          timers_(simulation.timers()),
          pvd_(config.output_dir / "particles.pvd") {
        if (simulation.comm().rank() != 0) return;
        if (wanted_.frames) {
            fs::create_directories(config_.output_dir / "frames");
            remove_old_series(config_.output_dir / "frames", std::regex(R"(frame_\d{6}\.png)"));
        }
        if (wanted_.vtp) {
            fs::create_directories(config_.output_dir / "vtp");
            remove_old_series(config_.output_dir / "vtp", std::regex(R"(particles_\d{6}\.vtp)"));
        }
        worker_ = std::make_unique<render::OutputWorker>(2);
    }

    ~SnapshotObserver() override {
        // The frame pipeline holds a GL context made on the worker: release it there too.
        if (!worker_) return;
        try {
            worker_->submit([this] { renderer_.reset(); });
        } catch (...) {  // the worker failed earlier; the renderer then goes with this object
        }
    }

    void start(const Simulation& simulation) override {
        record_energies(simulation);
        if (snapshots()) snapshot(simulation);
    }

    void after_step(const Simulation& simulation) override {
        if (!simulation.at_sample()) return;  // adaptive mode: between output times
        record_energies(simulation);
        if (snapshots() && simulation.samples_done() % config_.scene.visuals.frame_every == 0) snapshot(simulation);
    }

    void finish(const Simulation& simulation) override {
        if (simulation.comm().rank() != 0) return;
        if (wanted_.plot) {
            auto timer = timers_.time(wait_stage_);
            worker_->submit([this, samples = samples_] { plot(samples); });
        }
        {
            auto timer = timers_.time(wait_stage_);
            worker_->finish();
        }
        if (!wanted_.frames) return;
        const fs::path pattern = config_.output_dir / "frames" / "frame_%06d.png";
        const fs::path movie = config_.output_dir / "movie.mp4";
        if (!config_.quiet) {
            std::fprintf(stderr, "frames: ffmpeg -framerate 30 -i '%s' -pix_fmt yuv420p '%s'\n", pattern.c_str(),
                         movie.c_str());
        }
        if (!config_.movie) return;
        if (render::find_program("ffmpeg").empty()) {
            throw std::runtime_error("--movie: ffmpeg is not on the PATH (install the ffmpeg package)");
        }
        const int status = run_program({"ffmpeg", "-y", "-v", "error", "-framerate", "30", "-i", pattern.string(),
                                        "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", movie.string()});
        if (status != 0) throw std::runtime_error("--movie: ffmpeg failed with exit code " + std::to_string(status));
    }

private:
    bool snapshots() const { return config_.scene.visuals.snapshots() && (wanted_.frames || wanted_.vtp); }

    void record_energies(const Simulation& simulation) {
        if (simulation.comm().rank() != 0 || !wanted_.plot) return;
        const Energies& e = simulation.energies();
        samples_.push_back({simulation.time(), e.kinetic, e.potential, e.total});
    }

    void snapshot(const Simulation& simulation) {
        Particles all = simulation.gather();  // collective
        if (simulation.comm().rank() != 0) return;
        if (frame_ == 0) {
            style_ = {config_.scene.visuals.color_by, config_.scene.visuals.color_range,
                      config_.scene.visuals.width,    config_.scene.visuals.height,
                      config_.scene.params.h,         config_.scene.name,
                      config_.scene.box};
            if (style_.range[0] == style_.range[1]) style_.range = default_range(config_.scene, all);
        }
        auto samples =
            config_.scene.visuals.refresh_energy_plot && wanted_.plot ? samples_ : std::vector<render::EnergySample>{};
        auto timer = timers_.time(wait_stage_);
        worker_->submit(
            [this, all = std::move(all), time = simulation.time(), frame = frame_++, samples = std::move(samples)] {
                write(all, time, frame);
                if (!samples.empty()) plot(samples);
            });
    }

    // On the worker thread: the only thread that touches VTK.
    void write(const Particles& all, double time, long frame) {
        Statistics& s = *statistics_;
        if (wanted_.vtp) {
            const auto start = Clock::now();
            const std::string name = numbered("particles", frame, "vtp");
            render::write_vtp(all, config_.output_dir / "vtp" / name);
            pvd_.add(time, "vtp/" + name);
            s.vtp_seconds += seconds_since(start);
            ++s.vtp_files;
        }
        if (wanted_.frames) {
            if (!renderer_) renderer_ = std::make_unique<render::FrameRenderer>(style_);
            auto start = Clock::now();
            renderer_->render(all, time);
            s.render_seconds += seconds_since(start);
            start = Clock::now();
            renderer_->write_png(config_.output_dir / "frames" / numbered("frame", frame, "png"));
            s.png_seconds += seconds_since(start);
            ++s.frames;
        }
    }

    void plot(const std::vector<render::EnergySample>& samples) {
        if (samples.size() < 2) return;  // a curve needs two points (a run of T = 0 has one)
        const auto start = Clock::now();
        render::draw_energy_plot(samples, config_.scene.name, config_.scene.visuals.width, config_.scene.visuals.height,
                                 config_.output_dir / "energy.png");
        statistics_->plot_seconds += seconds_since(start);
        ++statistics_->plots;
    }

    const RunConfig& config_;
    Wanted wanted_;
    std::shared_ptr<Statistics> statistics_;
    int wait_stage_;
    StageTimers& timers_;
    render::PvdCollection pvd_;
    render::FrameStyle style_;
    std::vector<render::EnergySample> samples_;
    long frame_ = 0;
    std::unique_ptr<render::FrameRenderer> renderer_;
    std::unique_ptr<render::OutputWorker> worker_;  // last: joined first, while the rest still exists
};

// A run that went unstable stops at its last good state: this writes it as last_good_state.vtp,
// whatever the frame settings, so that the state before the blow-up can be looked at.
class LastGoodState final : public Observer {
public:
    explicit LastGoodState(fs::path file) : file_(std::move(file)) {}
    void start(const Simulation& simulation) override {
        if (simulation.comm().rank() == 0) fs::remove(file_);  // a previous run's
    }
    void finish(const Simulation& simulation) override {
        if (!simulation.went_unstable()) return;
        const Particles all = simulation.gather();  // collective
        if (simulation.comm().rank() == 0) render::write_vtp(all, file_);
    }

private:
    fs::path file_;
};

class VtkVisualOutputs final : public VisualOutputs {
public:
    VtkVisualOutputs(const RunConfig& config, Wanted wanted, std::unique_ptr<render::HeadlessDisplay> display)
        : config_(config), wanted_(wanted), display_(std::move(display)), statistics_(std::make_shared<Statistics>()) {}

    void add_observers(Simulation& simulation, Observers& observers) override {
        observers.push_back(std::make_unique<LastGoodState>(config_.output_dir / "last_good_state.vtp"));
        if (!wanted_.frames && !wanted_.vtp && !wanted_.plot) return;
        observers.push_back(std::make_unique<SnapshotObserver>(config_, wanted_, simulation, statistics_));
    }

    std::string render_mode() const override {
        if (!wanted_.frames && !wanted_.plot) return "none (nothing to render)";
        return display_ ? display_->mode() : "on rank 0";
    }

    std::vector<std::pair<std::string, double>> statistics() const override {
        const Statistics& s = *statistics_;
        const auto per = [](double seconds, long count) { return count > 0 ? seconds / count : 0.0; };
        return {{"frames", s.frames},
                {"vtp_files", s.vtp_files},
                {"energy_plots", s.plots},
                {"seconds_per_frame_render", per(s.render_seconds, s.frames)},
                {"seconds_per_frame_png", per(s.png_seconds, s.frames)},
                {"seconds_per_vtp", per(s.vtp_seconds, s.vtp_files)},
                {"seconds_per_energy_plot", per(s.plot_seconds, s.plots)},
                {"xvfb_pid", display_ ? static_cast<double>(display_->server()) : 0.0}};
    }

private:
    RunConfig config_;
    Wanted wanted_;
    std::unique_ptr<render::HeadlessDisplay> display_;
    std::shared_ptr<Statistics> statistics_;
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
    return std::make_unique<VtkVisualOutputs>(config, wanted, std::move(display));
}

}  // namespace sph
