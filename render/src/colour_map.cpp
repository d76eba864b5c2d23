#include "sph/render/colour_map.hpp"

#include <vtkColorTransferFunction.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>

#include "colour_map_tables.hpp"

namespace sph::render {
namespace {

constexpr int entries = 256;

// Moreland's cool-to-warm diverging map ("Diverging Color Maps for Scientific Visualization",
// 2009): its two end colours, interpolated in his Msh space, which VTK implements.
void fill_cool_to_warm(vtkLookupTable* table) {
    vtkNew<vtkColorTransferFunction> ramp;
    ramp->SetColorSpaceToDiverging();
    ramp->AddRGBPoint(0.0, 0.230, 0.299, 0.754);
    ramp->AddRGBPoint(1.0, 0.706, 0.016, 0.150);
    for (int i = 0; i < entries; ++i) {
        double rgb[3];
        ramp->GetColor(static_cast<double>(i) / (entries - 1), rgb);
        table->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
    }
}

}  // namespace

vtkLookupTable* make_lookup_table(ColorMap map, const std::array<double, 2>& range) {
    auto* table = vtkLookupTable::New();
    table->SetNumberOfTableValues(entries);
    switch (map) {
        case ColorMap::viridis:
        case ColorMap::inferno: {
            const auto& listed = map == ColorMap::viridis ? viridis_table : inferno_table;
            for (int i = 0; i < entries; ++i) table->SetTableValue(i, listed[i][0], listed[i][1], listed[i][2], 1.0);
            break;
        }
        case ColorMap::coolwarm:
            fill_cool_to_warm(table);
            break;
        case ColorMap::grey:
            // From near black to a grey still seen on the white background.
            for (int i = 0; i < entries; ++i) {
                const double level = 0.08 + 0.72 * i / (entries - 1);
                table->SetTableValue(i, level, level, level, 1.0);
            }
            break;
    }
    table->SetRange(range[0], range[1] > range[0] ? range[1] : range[0] + 1e-12);
    table->SetNanColor(1.0, 0.0, 1.0, 1.0);
    const auto above = above_range_colour(map), below = below_range_colour(map);
    table->SetAboveRangeColor(above[0], above[1], above[2], 1.0);
    table->SetBelowRangeColor(below[0], below[1], below[2], 1.0);
    table->UseAboveRangeColorOn();
    table->UseBelowRangeColorOn();
    return table;
}

}  // namespace sph::render
