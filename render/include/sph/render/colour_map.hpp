#pragma once
// The colours of a field's values in the frames: a colour map of 256 entries over the run's
// range, with colours of their own for values above and below it (as ParaView shows them) so
// that a particle beyond the range is seen as such and not as the range's end.

#include <array>

#include "sph/data/scene.hpp"
#include "sph/io/frame_colours.hpp"

class vtkLookupTable;

namespace sph::render {

/// A new table (the caller owns a reference) of `map` over `range`; NaN is magenta.
vtkLookupTable* make_lookup_table(ColorMap map, const std::array<double, 2>& range);

using sph::above_range_colour;  // the colours beyond the range: io/frame_colours.hpp
using sph::below_range_colour;

}  // namespace sph::render
