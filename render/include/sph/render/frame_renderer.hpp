#pragma once
// One offscreen VTK pipeline for the frames of a run: built once, fed new arrays every frame.
// Fixed camera on the whole box (any aspect), the walls drawn, particles as filled discs of radius
// h/2 (at least a pixel; points two pixels across below that), coloured by one field over a range
// fixed for the run, a colour bar with its title and units, the simulated time written on the frame.

#include <array>
#include <filesystem>
#include <memory>
#include <string>

#include "sph/data/particles.hpp"
#include "sph/data/scene.hpp"
#include "sph/render/png_file.hpp"

class vtkLookupTable;

namespace sph::render {

struct FrameStyle {
    ColorField field = ColorField::speed;
    std::array<double, 2> range = {0.0, 1.0};  ///< colour range, in the field's units
    int width = 1024, height = 1024;           ///< [pixels]
    double h = 0.01;                           ///< kernel radius [m]: discs have radius h / 2
    std::string title;                         ///< written above the time, usually the scene name
    Domain box;                                ///< drawn as the walls; the camera frames it
};

/// The colour of a field's values: a viridis-like ramp of 256 entries over `range`.
vtkLookupTable* make_lookup_table(const std::array<double, 2>& range);

/// Per-particle values of `field` [field units].
double field_value(const Particles& particles, std::size_t i, ColorField field);

class FrameRenderer {
public:
    explicit FrameRenderer(const FrameStyle& style);
    ~FrameRenderer();
    FrameRenderer(const FrameRenderer&) = delete;
    FrameRenderer& operator=(const FrameRenderer&) = delete;

    /// Renders the particles at simulated time `time` [s] into the window's buffer.
    void render(const Particles& particles, double time);
    /// The last rendered image, read back from the window into `image` (its buffer reused).
    void read_pixels(RgbImage& image);

    /// The pixel (column from the left, row from the top) at the centre of world point (x, y).
    std::array<int, 2> pixel_of(double x, double y) const;
    /// The lookup table used for the particles (owned by the renderer).
    vtkLookupTable* lookup_table() const;
    /// Background and wall colours, RGB in [0, 1].
    static constexpr std::array<double, 3> background = {1.0, 1.0, 1.0};
    static constexpr std::array<double, 3> wall_colour = {0.15, 0.15, 0.15};

private:
    bool watching_display_ = false;
    struct Pipeline;
    std::unique_ptr<Pipeline> pipeline_;
    FrameStyle style_;
};

}  // namespace sph::render
