#pragma once
// One offscreen VTK pipeline for the frames of a run: built once, fed new arrays every frame.
// Fixed camera on the whole box (any aspect) as the frame layout places it, the walls drawn where
// the particles' discs meet them (or round the layers of walls of dummy particles, drawn as grey
// discs), particles as filled discs of radius h/2 (at least a pixel; points
// two pixels across below that), coloured by one field over a range fixed for the run (values
// beyond it in colours of their own, and counted), a colour bar with its title, units and round
// ticks, the scene's name and the simulated time above the box.

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/data/scene.hpp"
#include "sph/io/frame_layout.hpp"
#include "sph/render/colour_map.hpp"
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
    ColorMap map = ColorMap::viridis;
    bool antialias = false;                    ///< FXAA: smooth disc edges, at a cost (README)
    /// Walls of dummy particles (boundary_particles.hpp), drawn as grey discs of the particles'
    /// size; the frame then shows their layers round the box, the walls' band outside them.
    std::vector<std::array<double, 2>> wall_particles = {};
};

/// How many particles of a frame lay outside its colour range, and the extremes of its values.
struct FrameValues {
    long below = 0, above = 0;
    double lowest = 0, highest = 0;  ///< over the finite values
};

/// Per-particle values of `field` [field units].
double field_value(const Particles& particles, std::size_t i, ColorField field);

class FrameRenderer {
public:
    explicit FrameRenderer(const FrameStyle& style);
    ~FrameRenderer();
    FrameRenderer(const FrameRenderer&) = delete;
    FrameRenderer& operator=(const FrameRenderer&) = delete;

    /// Renders the particles at simulated time `time` [s] into the window's buffer.
    FrameValues render(const Particles& particles, double time);
    /// The last rendered image, read back from the window into `image` (its buffer reused).
    void read_pixels(RgbImage& image);

    /// The pixel (column from the left, row from the top) at the centre of world point (x, y).
    std::array<int, 2> pixel_of(double x, double y) const;
    /// The lookup table used for the particles (owned by the renderer).
    vtkLookupTable* lookup_table() const;
    /// Where the frame's parts are, and the colour strip's part of the bar [pixels, rows from the bottom].
    const FrameLayout& layout() const { return layout_; }
    PixelBox colour_strip() const;
    /// Background and wall colours, RGB in [0, 1].
    static constexpr std::array<double, 3> background = {1.0, 1.0, 1.0};
    static constexpr std::array<double, 3> wall_colour = {0.15, 0.15, 0.15};
    static constexpr std::array<double, 3> wall_particle_colour = {0.62, 0.62, 0.62};

private:
    void add_decorations(const FrameLayout& layout);  // caption, colour bar and their texts
    bool has_below_swatch() const;

    bool watching_display_ = false;
    struct Pipeline;
    std::unique_ptr<Pipeline> pipeline_;
    FrameStyle style_;
    FrameLayout layout_;
};

}  // namespace sph::render
