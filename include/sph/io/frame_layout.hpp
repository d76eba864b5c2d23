#pragma once
// Where the parts of a frame go: the box as large as the frame allows, the caption (scene and
// time) right above it, the colour bar right of it and as tall as it, the whole group centred. A
// frame whose size is not given is as tall as this layout needs at its width, so that nothing is
// left empty. No VTK here: the scene reader needs the fitted height of a build without it.

#include "sph/data/domain.hpp"

namespace sph {

/// A rectangle of the frame [pixels], rows counted from the bottom, as GL and VTK count them.
struct PixelBox {
    double left = 0, bottom = 0, width = 0, height = 0;
    double right() const { return left + width; }
    double top() const { return bottom + height; }
};

struct FrameLayout {
    int text_size = 10;      ///< of the caption and the colour bar's labels [pixels]
    bool decorated = true;   ///< false on a frame too small for text: the box alone fills it
    double pixels_per_metre = 1;
    PixelBox box;            ///< the box's outer edges
    PixelBox bar;            ///< the colour strip
    double caption_left = 0, title_bottom = 0, clock_bottom = 0;
    double labels_left = 0;  ///< left edge of the colour bar's labels
    double bar_title_right = 0;  ///< the bar's title ends here, on the clock's line
    double wall_pixels = 2;  ///< the least thickness of a drawn wall
};

FrameLayout lay_out_frame(int width, int height, const Domain& box);

/// The height of a frame `width` pixels wide that the layout fills, even (video encoders need it).
int fitted_frame_height(int width, const Domain& box);

}  // namespace sph
