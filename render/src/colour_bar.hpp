#pragma once
// The frames' colour bar, drawn in the frame's pixels where the layout puts it: the strip as
// tall as the box, a label at every round value (nice_scale) beside a tick at its exact height,
// and swatches of the above- and below-range colours at its ends.

#include <array>

#include "sph/io/frame_layout.hpp"

class vtkLookupTable;
class vtkRenderer;
class vtkTextProperty;

namespace sph::render {

struct ColourBarSpec {
    const FrameLayout& layout;
    vtkLookupTable* table;
    std::array<double, 2> range;
    bool below_swatch;                    ///< a field whose values can fall below the range
    void (*style_text)(vtkTextProperty*, int size);
};

/// Adds the bar's props to `renderer`, which keeps them.
void add_colour_bar(vtkRenderer* renderer, const ColourBarSpec& spec);

/// The strip's part of the bar's rectangle: what the swatches leave [pixels, rows from the bottom].
PixelBox colour_strip(const FrameLayout& layout, bool below_swatch);

}  // namespace sph::render
