#pragma once
// The VTK outputs' machinery on rank 0, behind the observers of visual_outputs.cpp.

#include <array>
#include <atomic>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <variant>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/io/run_config.hpp"
#include "sph/render/energy_plot.hpp"
#include "sph/render/frame_renderer.hpp"
#include "sph/render/movie.hpp"
#include "sph/render/output_worker.hpp"
#include "sph/render/png_file.hpp"
#include "sph/render/vtp_series.hpp"
#include "sph/run/run_view.hpp"
#include "in_frame_order.hpp"

namespace sph::visuals {

// What the workers measured.
struct Statistics {
    long frames = 0, vtp_files = 0, plots = 0;
    double render_seconds = 0, readback_seconds = 0, encode_seconds = 0, png_write_seconds = 0;
    double vtp_seconds = 0, plot_seconds = 0;
    double waiting_seconds = 0;         ///< the solver's wait for the workers (on the ranks' side)
    /// Over the frames: the extremes of the colouring field, and the most particles of one frame
    /// below and above the colour range.
    render::FrameValues values_seen{0, 0, std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity()};
    long frames_out_of_range = 0;  ///< frames with a particle outside the colour range
    long frames_rendered = 0;      ///< of the whole run (a restart continues the count), unlike frames
    std::array<double, 2> colour_range = {0, 0};
    InFrameOrder<std::monostate> whole;  ///< snapshots written whole; whole.next(): all below it are
    std::map<long, int> parts_written;   ///< of the snapshots not yet whole: files written (.vtp, PNG)
    std::size_t encoders = 0;
};

struct Wanted {
    bool frames, vtp, plot, movie;
    bool stream = false;  ///< --movie without PNG frames: rendered frames go straight to ffmpeg
    bool renders() const { return frames || stream; }
};

// What the visual observers share on rank 0: the render thread, which owns every GL object and
// renders the frames (at most two snapshots in flight), the encoders, which write the PNG and
// .vtp files, the movie stream, and what they measured.
class VisualPipeline {
public:
    VisualPipeline(const RunConfig& config, Wanted wanted);

    ~VisualPipeline();
    VisualPipeline(const VisualPipeline&) = delete;
    VisualPipeline& operator=(const VisualPipeline&) = delete;

    // Read while the worker runs (run.json is written at the start and at every checkpoint).
    Statistics statistics() const;

    /// `elastic`: NaN unless the scene plots it.
    void record(double time, const Energies& e, double elastic) {
        samples_.push_back({time, e.kinetic, e.potential, e.total, elastic});
    }

    // A .vtp file and a frame of the gathered particles, and the energy plot so far when the scene
    // redraws it at every frame.
    void snapshot(Particles all, double time);

    void submit_plot();

    // After the frames: what the colour range left out and a range that would cover it, or "".
    std::string out_of_range_note() const;

    // `act` runs once, the first time a snapshot has to wait for the render thread after the
    // first snapshot is out.
    void when_falling_behind(std::function<void()> act) { falling_behind_ = std::move(act); }

    // What the series needs to continue after a restart: the next frame's number, the colour
    // range (from the initial state unless the scene gives one) and the .pvd's entries.
    std::string saved_series();
    // After a failure (a lost display, a failed write): the series as far as it is whole, which
    // a restart continues with the next frame numbers from its checkpoint's state on.
    std::string saved_series_after_failure();
    void resume_series(const std::string& saved);
    std::string saved_samples() const;
    void resume_samples(const std::string& saved);

    // Waits until every file is written; rethrows the workers' first failure.
    void drain();
    // Ends the streamed movie (Wanted::stream), after every frame.
    void finish_movie();

private:
    // The next frame's number, the colour range and the .pvd's entries of the frames before `next`.
    std::string series_up_to(long next) const;

    // Frames and .vtp files numbered from `first` on are an earlier run's (or came after the
    // checkpoint a run continues from): they would join this run's series.
    void clear_series_from(long first);

    // Returns whether it had to wait for the render thread.
    bool submit(render::OutputWorker::Job job);

    // On the worker thread: the only thread that touches VTK. The frame's pixels go to an
    // encoder, so that the next frame renders while this one is encoded and written.
    void write(const std::shared_ptr<const Particles>& all, double time, long frame);
    void add_to_series(long frame, double time, const std::string& file);

    void part_written(Statistics& s, long frame) const;
    render::RgbImage spare_image();
    void give_back(render::RgbImage image);

    void plot(const std::vector<render::EnergySample>& samples);

    const RunConfig& config_;
    Wanted wanted_;
    template <typename Change>
    void count(Change&& change) {
        const std::lock_guard<std::mutex> lock(statistics_mutex_);
        change(statistics_);
    }
    mutable std::mutex statistics_mutex_;
    Statistics statistics_;
    mutable std::mutex series_mutex_;  // the .pvd, which encoders add to
    render::PvdCollection pvd_;
    InFrameOrder<std::pair<double, std::string>> series_order_;
    render::FrameStyle style_;
    std::vector<render::EnergySample> samples_;
    long frame_ = 0;
    bool series_cleared_ = false;
    std::function<void()> falling_behind_;
    std::atomic<bool> first_snapshot_out_{false};  // set on the render thread
    std::unique_ptr<render::MovieStream> movie_;  // fed by the render thread
    std::mutex spare_mutex_;
    std::vector<render::RgbImage> spare_images_;
    std::unique_ptr<render::FrameRenderer> renderer_;
    std::unique_ptr<render::OutputWorker> encoders_;  // joined after the worker, which feeds them
    std::unique_ptr<render::OutputWorker> worker_;    // last: joined first, while the rest still exists
};

}  // namespace sph::visuals
