#include "visual_pipeline.hpp"

#include "scene_style.hpp"

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <utility>

#include "sph/model/boundary_particles.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/data/names.hpp"
#include "sph/io/byte_codec.hpp"
#include "sph/io/files.hpp"
#include "sph/io/text.hpp"
#include "sph/model/integrator.hpp"
#include "sph/render/headless_display.hpp"
#include "sph/render/nice_scale.hpp"
#include "sph/render/png_file.hpp"

namespace sph::visuals {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// The cores this process may run on, less the one its solver steps on: the encoders' default.
std::size_t idle_cores() {
    cpu_set_t allowed;
    const int cores = sched_getaffinity(0, sizeof allowed, &allowed) == 0 ? CPU_COUNT(&allowed) : 1;
    return static_cast<std::size_t>(std::max(1, cores - 1));
}

std::string numbered(const char* stem, long number, const char* extension) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_%06ld.%s", stem, number, extension);
    return name;
}

// The datasets every time of the series lists beside the particles: the walls' band, and their
// particles when the walls are made of them.
std::vector<std::string> static_parts(const Scene& scene, bool vtp) {
    if (!vtp) return {};
    if (scene.walls == WallMode::dummy_particles) return {"box.vtp", "boundary.vtp"};
    return {"box.vtp"};
}

}  // namespace

VisualPipeline::VisualPipeline(const RunConfig& config, Wanted wanted)
    : config_(config), wanted_(wanted), pvd_(config.output_dir / "particles.pvd", static_parts(config.scene, wanted.vtp)) {
    // VTK's own threads (TBB) left out, unless the user chose otherwise: the encoders already
    // share the cores with the solver, and a .vtp's range computations over a few thousand
    // values cost more to hand out than to do (a TBB thread spun beside every run with .vtp
    // files). Read by VTK when it first runs a parallel loop, which is after this.
    setenv("VTK_SMP_BACKEND_IN_USE", "Sequential", 0);
    if (wanted_.frames) fs::create_directories(config_.output_dir / "frames");
    if (wanted_.vtp) {
        fs::create_directories(config_.output_dir / "vtp");
        render::write_box_vtp(config.scene.box, config.scene.params.h, config_.output_dir / "box.vtp");
        if (config.scene.walls == WallMode::dummy_particles) {
            // The walls' particles depend only on the scene, and never move.
            const BoundaryParticles walls = boundary_particles_of(config.scene);
            render::write_boundary_vtp(walls.x(), walls.y(), config_.output_dir / "boundary.vtp");
        }
    }
    if (wanted_.stream) {
        movie_ = std::make_unique<render::MovieStream>(config_.output_dir, config.scene.visuals.width,
                                                       config.scene.visuals.height);
    }
    const std::size_t encoders = config.encoders > 0 ? config.encoders : idle_cores();
    statistics_.encoders = encoders;
    // Each encoder holds a frame's PNG and .vtp jobs and has as many waiting: a frame of
    // 1024 x 1024 is 3 MB.
    encoders_ = std::make_unique<render::OutputWorker>(4 * encoders, encoders);
    worker_ = std::make_unique<render::OutputWorker>(2);
}

VisualPipeline::~VisualPipeline() {
    // A window on an X server that went away cannot be closed (Xlib would wait for the
    // server forever): it is left to the end of the process.
    if (render::display_was_lost()) (void)renderer_.release();
    // The frame pipeline holds a GL context made on the worker: release it there too.
    try {
        worker_->submit([this] { renderer_.reset(); });
    } catch (...) {  // the worker failed earlier; the renderer then goes with this object
    }
}

Statistics VisualPipeline::statistics() const {
    const std::lock_guard<std::mutex> lock(statistics_mutex_);
    return statistics_;
}

void VisualPipeline::snapshot(Particles all, double time) {
    if (!series_cleared_) clear_series_from(frame_);
    if (frame_ == 0) {
        const Scene& scene = config_.scene;
        const auto& given = scene.visuals.color_range;
        style_ = frame_style(scene, given[0] != given[1] ? given : default_range(scene, all));
        count([&](Statistics& s) { s.colour_range = style_.range; });
    }
    auto samples =
        config_.scene.visuals.refresh_energy_plot && wanted_.plot ? samples_ : std::vector<render::EnergySample>{};
    const bool waited = submit([this, all = std::make_shared<const Particles>(std::move(all)), time,
                                frame = frame_++, samples = std::move(samples)] {
        write(all, time, frame);
        if (!samples.empty()) plot(samples);
        first_snapshot_out_.store(true);
    });
    // A wait while the first snapshot was still being made is the render thread setting up (its
    // window, context and shaders: a few hundred ms on llvmpipe), not a pace it cannot keep.
    if (waited && first_snapshot_out_.load() && falling_behind_) std::exchange(falling_behind_, nullptr)();
}

void VisualPipeline::submit_plot() {
    submit([this, samples = samples_] { plot(samples); });
}

std::string VisualPipeline::out_of_range_note() const {
    const Statistics s = statistics();
    if (s.frames_out_of_range == 0) return "";
    const std::string unit(unit_of(style_.field));
    const render::NiceScale covering = render::nice_scale(std::min(s.colour_range[0], s.values_seen.lowest),
                                                          std::max(s.colour_range[1], s.values_seen.highest), 5, true);
    char note[512];
    std::snprintf(note, sizeof note,
                  "%ld of %ld frames show particles beyond the colour range [%.4g, %.4g] %s in its end colours "
                  "(at most %ld below and %ld above it in a frame; values from %.4g to %.4g %s): "
                  "--color-range %.4g %.4g covers them",
                  s.frames_out_of_range, s.frames_rendered, s.colour_range[0], s.colour_range[1], unit.c_str(),
                  s.values_seen.below, s.values_seen.above, s.values_seen.lowest, s.values_seen.highest,
                  unit.c_str(), covering.lo, covering.hi);
    return note;
}

std::string VisualPipeline::saved_series() {
    drain();  // every file of the series so far is whole before a checkpoint counts on it
    return series_up_to(frame_);
}

std::string VisualPipeline::saved_series_after_failure() {
    worker_->settle();
    encoders_->settle();
    return series_up_to(statistics().whole.next());
}

void VisualPipeline::resume_series(const std::string& saved) {
    if (saved.empty()) return;  // no series then: this one starts at the restart
    ByteReader in(saved);
    frame_ = static_cast<long>(in.i64());
    count([&](Statistics& s) {
        s.whole.continue_at(frame_);
    });
    style_ = frame_style(config_.scene, {in.f64(), in.f64()});
    count([&](Statistics& s) {
        s.colour_range = style_.range;
        s.frames_rendered = in.i64();
        s.frames_out_of_range = in.i64();
        s.values_seen.below = in.i64();
        s.values_seen.above = in.i64();
        s.values_seen.lowest = in.f64();
        s.values_seen.highest = in.f64();
    });
    render::PvdCollection::Entries entries(in.u64());
    for (auto& [time, file] : entries) {
        time = in.f64();
        file = in.text();
    }
    {
        const std::lock_guard<std::mutex> lock(series_mutex_);
        series_order_.continue_at(static_cast<long>(entries.size()));
        if (wanted_.vtp) pvd_.restore(std::move(entries));
    }
    clear_series_from(frame_);
}

std::string VisualPipeline::saved_samples() const {
    ByteWriter out;
    out.u64(samples_.size());
    for (const auto& s : samples_) {
        for (const double v : {s.time, s.kinetic, s.potential, s.total}) out.f64(v);
    }
    // Whether the samples hold the elastic energy, so that a restart that asks otherwise reads them.
    const bool elastic = config_.scene.visuals.plot_elastic_energy;
    out.boolean(elastic);
    if (elastic) {
        for (const auto& s : samples_) out.f64(s.elastic);
    }
    return out.take();
}

void VisualPipeline::resume_samples(const std::string& saved) {
    if (saved.empty()) return;
    ByteReader in(saved);
    samples_.resize(in.u64());
    for (auto& s : samples_) s = {in.f64(), in.f64(), in.f64(), in.f64()};
    // A checkpoint of a run that did not plot it leaves the curve empty up to the restart; one
    // that did is not drawn by a restart that does not.
    if (in.boolean()) {
        const bool wanted = config_.scene.visuals.plot_elastic_energy;
        for (auto& s : samples_) {
            const double elastic = in.f64();
            if (wanted) s.elastic = elastic;
        }
    }
}

void VisualPipeline::drain() {
    const auto start = Clock::now();
    worker_->finish();  // first: its jobs hand frames to the encoders
    encoders_->finish();
    count([&](Statistics& s) { s.waiting_seconds += seconds_since(start); });
}

std::string VisualPipeline::series_up_to(long next) const {
    ByteWriter out;
    out.i64(next);
    out.f64(style_.range[0]);
    out.f64(style_.range[1]);
    // What the frames so far showed beyond the range, for run.json and the note at the end.
    const Statistics s = statistics();
    out.i64(s.frames_rendered);
    out.i64(s.frames_out_of_range);
    out.i64(s.values_seen.below);
    out.i64(s.values_seen.above);
    out.f64(s.values_seen.lowest);
    out.f64(s.values_seen.highest);
    const std::lock_guard<std::mutex> lock(series_mutex_);
    const auto& entries = pvd_.entries();
    const std::size_t kept = std::min(entries.size(), static_cast<std::size_t>(next));
    out.u64(kept);
    for (std::size_t k = 0; k < kept; ++k) {
        out.f64(entries[k].first);
        out.text(entries[k].second);
    }
    return out.take();
}

void VisualPipeline::clear_series_from(long first) {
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

bool VisualPipeline::submit(render::OutputWorker::Job job) {
    const auto start = Clock::now();
    const bool waited = worker_->submit(std::move(job));
    count([&](Statistics& s) { s.waiting_seconds += seconds_since(start); });
    return waited;
}

void VisualPipeline::write(const std::shared_ptr<const Particles>& all, double time, long frame) {
    if (wanted_.vtp) {
        encoders_->submit([this, all, time, frame] {
            const auto start = Clock::now();
            const std::string name = numbered("particles", frame, "vtp");
            render::write_vtp(*all, time, config_.output_dir / "vtp" / name);
            add_to_series(frame, time, "vtp/" + name);
            count([&](Statistics& s) {
                s.vtp_seconds += seconds_since(start);
                ++s.vtp_files;
                part_written(s, frame);
            });
        });
    }
    if (!wanted_.renders()) return;
    if (!renderer_) renderer_ = std::make_unique<render::FrameRenderer>(style_);
    auto start = Clock::now();
    const render::FrameValues values = renderer_->render(*all, time);
    count([&](Statistics& s) {
        s.render_seconds += seconds_since(start);
        s.values_seen.lowest = std::min(s.values_seen.lowest, values.lowest);
        s.values_seen.highest = std::max(s.values_seen.highest, values.highest);
        s.values_seen.below = std::max(s.values_seen.below, values.below);
        s.values_seen.above = std::max(s.values_seen.above, values.above);
        s.frames_out_of_range += values.below + values.above > 0;
        ++s.frames_rendered;
    });
    start = Clock::now();
    render::RgbImage image = spare_image();
    renderer_->read_pixels(image);
    count([&](Statistics& s) { s.readback_seconds += seconds_since(start); });
    if (movie_) movie_->add(image);  // here, in frame order
    if (!wanted_.frames) {
        give_back(std::move(image));
        return;
    }
    encoders_->submit([this, image = std::move(image), frame]() mutable {
        const auto encoding = Clock::now();
        const std::vector<std::uint8_t> png = render::encode_png(image);
        give_back(std::move(image));
        const auto writing = Clock::now();
        render::write_png(png, config_.output_dir / "frames" / numbered("frame", frame, "png"));
        count([&](Statistics& s) {
            s.encode_seconds += std::chrono::duration<double>(writing - encoding).count();
            s.png_write_seconds += seconds_since(writing);
            ++s.frames;
            part_written(s, frame);
        });
    });
}

void VisualPipeline::finish_movie() {
    drain();
    if (movie_) movie_->finish();
}

// Encoders write the .vtp files in any order; the .pvd lists them in frame order, each once the
// files before it are listed, so that it never names a file that is not whole.
void VisualPipeline::add_to_series(long frame, double time, const std::string& file) {
    const std::lock_guard<std::mutex> lock(series_mutex_);
    series_order_.arrive(frame, {time, file}, [this](const auto& entry) { pvd_.add(entry.first, entry.second); });
}

// Frames' buffers go round between the render thread and the encoders: a fresh 3 MB buffer per
// frame costs its page faults every time.
render::RgbImage VisualPipeline::spare_image() {
    const std::lock_guard<std::mutex> lock(spare_mutex_);
    if (spare_images_.empty()) return {};
    render::RgbImage image = std::move(spare_images_.back());
    spare_images_.pop_back();
    return image;
}

void VisualPipeline::give_back(render::RgbImage image) {
    const std::lock_guard<std::mutex> lock(spare_mutex_);
    spare_images_.push_back(std::move(image));
}

void VisualPipeline::part_written(Statistics& s, long frame) const {
    const int parts = (wanted_.vtp ? 1 : 0) + (wanted_.frames ? 1 : 0);
    if (++s.parts_written[frame] < parts) return;
    s.parts_written.erase(frame);
    s.whole.arrive(frame, {}, [](std::monostate) {});
}

void VisualPipeline::plot(const std::vector<render::EnergySample>& samples) {
    if (samples.size() < 2) return;  // a curve needs two points (a run of T = 0 has one)
    const auto start = Clock::now();
    const int width = config_.scene.visuals.width;
    render::draw_energy_plot(samples, valid_utf8(config_.scene.name), width, render::energy_plot_height(width),
                             config_.output_dir / "energy.png");
    count([&](Statistics& s) {
        s.plot_seconds += seconds_since(start);
        ++s.plots;
    });
}

}  // namespace sph::visuals
