#include "sph/render/chart.hpp"

#include "sph/io/files.hpp"
#include "sph/render/headless_display.hpp"
#include "sph/render/vtk_files.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <limits>
#include <tuple>
#include <stdexcept>

namespace sph::render {
namespace {

vtkNew<vtkTable> table_of(const Series& series) {
    vtkNew<vtkTable> table;
    for (const auto* values : {&series.x, &series.y}) {
        vtkNew<vtkDoubleArray> column;
        column->SetName(values == &series.x ? "x" : series.name.c_str());
        column->SetNumberOfTuples(static_cast<vtkIdType>(values->size()));
        for (std::size_t i = 0; i < values->size(); ++i) column->SetValue(static_cast<vtkIdType>(i), (*values)[i]);
        table->AddColumn(column);
    }
    return table;
}

int marker_of(Series::Marker marker) {
    switch (marker) {
        case Series::cross:
            return vtkPlotPoints::CROSS;
        case Series::square:
            return vtkPlotPoints::SQUARE;
        case Series::diamond:
            return vtkPlotPoints::DIAMOND;
        case Series::circle:
            break;
    }
    return vtkPlotPoints::CIRCLE;
}

}  // namespace

void draw_chart(const Chart& spec, const std::filesystem::path& file) {
    throw_if_display_lost();  // a new window on a server that went away would abort the process
    vtkNew<vtkContextView> view;
    view->GetRenderWindow()->SetOffScreenRendering(1);
    view->GetRenderWindow()->SetMultiSamples(0);
    view->GetRenderWindow()->SetSize(spec.width, spec.height);
    view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
    vtkNew<vtkChartXY> chart;
    view->GetScene()->AddItem(chart);
    chart->SetTitle(spec.title);
    chart->GetTitleProperties()->SetFontSize(std::max(12, spec.height / 40));
    chart->SetShowLegend(true);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::CENTER);
    chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(spec.x_title);
    chart->GetAxis(vtkAxis::LEFT)->SetTitle(spec.y_title);
    for (const int axis : {vtkAxis::BOTTOM, vtkAxis::LEFT}) {
        chart->GetAxis(axis)->GetTitleProperties()->SetFontSize(std::max(10, spec.height / 50));
        chart->GetAxis(axis)->GetLabelProperties()->SetFontSize(std::max(9, spec.height / 60));
    }
    // The tables must outlive the render: the plots keep only references to them.
    std::vector<vtkNew<vtkTable>> tables;
    for (const Series& series : spec.series) {
        if (series.x.empty()) continue;
        tables.push_back(table_of(series));
        vtkPlot* plot = chart->AddPlot(series.style == Series::points ? vtkChart::POINTS : vtkChart::LINE);
        plot->SetInputData(tables.back(), 0, 1);
        plot->SetColor(series.colour[0], series.colour[1], series.colour[2], 255);
        plot->SetWidth(series.width);
        if (auto* points = vtkPlotPoints::SafeDownCast(plot); points && series.style != Series::line) {
            points->SetMarkerStyle(marker_of(series.marker));
            points->SetMarkerSize(series.style == Series::points ? 2.5f * series.width : 2.0f * series.width);
        } else if (points) {
            points->SetMarkerStyle(vtkPlotPoints::NONE);
        }
    }
    chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(spec.log_x);
    chart->GetAxis(vtkAxis::LEFT)->SetLogScale(spec.log_y);
    // On a log axis VTK puts the extreme points on the frame, half hidden: widen it a little.
    for (const auto& [axis, log, pick] : {std::tuple{vtkAxis::BOTTOM, spec.log_x, &Series::x},
                                          std::tuple{vtkAxis::LEFT, spec.log_y, &Series::y}}) {
        if (!log) continue;
        double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
        for (const Series& series : spec.series) {
            for (const double v : series.*pick) {
                if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
            }
        }
        if (!(hi > 0)) continue;
        chart->GetAxis(axis)->SetBehavior(vtkAxis::FIXED);
        chart->GetAxis(axis)->SetRange(lo / 1.3, hi * 1.3);
    }
    view->GetRenderWindow()->Render();
    // A log scale becomes active during the first paint, after the plots took their points in
    // linear coordinates: a second render draws them on the log axes.
    if (spec.log_x || spec.log_y) view->GetRenderWindow()->Render();

    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(view->GetRenderWindow());
    grab->ShouldRerenderOff();
    grab->ReadFrontBufferOff();
    grab->SetInputBufferTypeToRGB();
    vtkNew<vtkPNGWriter> png;
    png->SetInputConnection(grab->GetOutputPort());
    write_whole(*png, file);
}

}  // namespace sph::render
