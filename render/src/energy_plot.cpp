#include "sph/render/energy_plot.hpp"

#include "sph/render/chart.hpp"

#include <algorithm>
#include <cmath>

namespace sph::render {

void draw_energy_plot(const std::vector<EnergySample>& samples, const std::string& title, int width, int height,
                      const std::filesystem::path& file) {
    Chart chart;
    chart.title = title + ": energy";
    chart.x_title = "time [s]";
    chart.y_title = "energy [J/m]";
    chart.width = width;
    chart.height = height;
    // The stored elastic energy is of another scale (about 12,000 J/m beside a total of 225 in the
    // block drop), so it is read on an axis of its own, on the right.
    chart.right_y_title = "elastic energy [J/m]";
    const char* names[] = {"kinetic", "potential", "total", "elastic (right axis)"};
    const bool elastic = std::any_of(samples.begin(), samples.end(), [](const EnergySample& s) { return std::isfinite(s.elastic); });
    for (int c = 0; c < (elastic ? 4 : 3); ++c) {
        Series series;
        series.name = names[c];
        series.colour = {energy_curve_colours[c][0], energy_curve_colours[c][1], energy_curve_colours[c][2]};
        series.right_axis = c == 3;
        for (const EnergySample& s : samples) {
            series.x.push_back(s.time);
            series.y.push_back(c == 0 ? s.kinetic : c == 1 ? s.potential : c == 2 ? s.total : s.elastic);
        }
        chart.series.push_back(std::move(series));
    }
    draw_chart(chart, file);
}

}  // namespace sph::render
