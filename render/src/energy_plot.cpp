#include "sph/render/energy_plot.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <stdexcept>

namespace sph::render {

void draw_energy_plot(const std::vector<EnergySample>& samples, const std::string& title, int width, int height,
                      const std::filesystem::path& file) {
    vtkNew<vtkTable> table;
    const char* names[] = {"time", "kinetic", "potential", "total"};
    vtkDoubleArray* columns[4];
    for (int c = 0; c < 4; ++c) {
        vtkNew<vtkDoubleArray> column;
        column->SetName(names[c]);
        column->SetNumberOfTuples(static_cast<vtkIdType>(samples.size()));
        table->AddColumn(column);
        columns[c] = column;
    }
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const auto row = static_cast<vtkIdType>(i);
        columns[0]->SetValue(row, samples[i].time);
        columns[1]->SetValue(row, samples[i].kinetic);
        columns[2]->SetValue(row, samples[i].potential);
        columns[3]->SetValue(row, samples[i].total);
    }

    vtkNew<vtkContextView> view;
    view->GetRenderWindow()->SetOffScreenRendering(1);
    view->GetRenderWindow()->SetMultiSamples(0);
    view->GetRenderWindow()->SetSize(width, height);
    view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
    vtkNew<vtkChartXY> chart;
    view->GetScene()->AddItem(chart);
    chart->SetTitle(title + ": energy");
    chart->GetTitleProperties()->SetFontSize(std::max(12, height / 40));
    chart->SetShowLegend(true);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::CENTER);
    chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("time [s]");
    chart->GetAxis(vtkAxis::LEFT)->SetTitle("energy [J/m]");
    for (const int axis : {vtkAxis::BOTTOM, vtkAxis::LEFT}) {
        chart->GetAxis(axis)->GetTitleProperties()->SetFontSize(std::max(10, height / 50));
        chart->GetAxis(axis)->GetLabelProperties()->SetFontSize(std::max(9, height / 60));
    }
    for (int c = 1; c <= 3; ++c) {
        vtkPlot* line = chart->AddPlot(vtkChart::LINE);
        line->SetInputData(table, 0, c);
        line->SetColor(energy_curve_colours[c - 1][0], energy_curve_colours[c - 1][1], energy_curve_colours[c - 1][2],
                       255);
        line->SetWidth(2.0);
    }
    view->GetRenderWindow()->Render();

    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(view->GetRenderWindow());
    grab->ShouldRerenderOff();
    grab->ReadFrontBufferOff();
    grab->SetInputBufferTypeToRGB();
    vtkNew<vtkPNGWriter> png;
    png->SetInputConnection(grab->GetOutputPort());
    png->SetFileName(file.c_str());
    png->Write();
    if (png->GetErrorCode() != 0) throw std::runtime_error(file.string() + ": write failed");
}

}  // namespace sph::render
