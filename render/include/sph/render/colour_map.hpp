#pragma once
// The colours of a field's values in the frames: a colour map of 256 entries over the run's
// range, with colours of their own for values above and below it (as ParaView shows them) so
// that a particle beyond the range is seen as such and not as the range's end.

#include <array>

#include "sph/data/scene.hpp"

class vtkLookupTable;

namespace sph::render {

/// A new table (the caller owns a reference) of `map` over `range`; NaN is magenta.
vtkLookupTable* make_lookup_table(ColorMap map, const std::array<double, 2>& range);

/// The colours of values above and below the range, RGB in [0, 1]: far from every colour of the map.
std::array<double, 3> above_range_colour(ColorMap map);
std::array<double, 3> below_range_colour(ColorMap map);

}  // namespace sph::render
