#include "sph/render/vtp_series.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <stdexcept>

#include "sph/io/files.hpp"
#include "sph/render/vtk_files.hpp"
#include "sph/io/number_format.hpp"

namespace sph::render {

void write_vtp(const Particles& particles, const std::filesystem::path& file) {
    const auto n = static_cast<vtkIdType>(particles.size());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(n);
    vtkNew<vtkCellArray> vertices;
    vtkNew<vtkDoubleArray> velocity, speed, density, pressure;
    vtkNew<vtkTypeInt64Array> id;
    velocity->SetName("velocity");
    velocity->SetNumberOfComponents(3);
    velocity->SetNumberOfTuples(n);
    for (auto* array : {speed.Get(), density.Get(), pressure.Get()}) array->SetNumberOfTuples(n);
    speed->SetName("speed");
    density->SetName("density");
    pressure->SetName("pressure");
    id->SetName("id");
    id->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i) {
        points->SetPoint(i, particles.x[i], particles.y[i], 0.0);
        vertices->InsertNextCell(1, &i);
        velocity->SetTuple3(i, particles.vx[i], particles.vy[i], 0.0);
        speed->SetValue(i, std::hypot(particles.vx[i], particles.vy[i]));
        density->SetValue(i, particles.rho[i]);
        pressure->SetValue(i, particles.p[i]);
        id->SetValue(i, particles.id[i]);
    }
    vtkNew<vtkPolyData> cloud;
    cloud->SetPoints(points);
    cloud->SetVerts(vertices);
    for (vtkDataArray* array : {static_cast<vtkDataArray*>(velocity.Get()), static_cast<vtkDataArray*>(speed.Get()),
                                static_cast<vtkDataArray*>(density.Get()), static_cast<vtkDataArray*>(pressure.Get()),
                                static_cast<vtkDataArray*>(id.Get())}) {
        cloud->GetPointData()->AddArray(array);
    }
    cloud->GetPointData()->SetActiveScalars("speed");
    cloud->GetPointData()->SetActiveVectors("velocity");

    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetInputData(cloud);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();   // raw binary, not base64
    writer->SetCompressorTypeToLZ4();  // a quarter of zlib's time at 10^5 particles; ParaView reads both
    write_whole(*writer, file);
}

void PvdCollection::add(double time, const std::string& relative_path) {
    entries_.emplace_back(time, relative_path);
    try {
        write();
    } catch (...) {  // not listed: a later add must not list it twice
        entries_.pop_back();
        throw;
    }
}

void PvdCollection::restore(Entries entries) {
    entries_ = std::move(entries);
    write();
}

void PvdCollection::write() const {
    std::string text =
        "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <Collection>\n";
    for (const auto& [t, path] : entries_) {
        text += "    <DataSet timestep=\"";
        append_number(text, t);
        text += "\" group=\"\" part=\"0\" file=\"" + path + "\"/>\n";
    }
    text += "  </Collection>\n</VTKFile>\n";
    write_atomically(file_, text);
}

}  // namespace sph::render
