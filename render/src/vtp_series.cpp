#include "sph/render/vtp_series.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sph/io/files.hpp"
#include "sph/render/vtk_files.hpp"
#include "sph/io/number_format.hpp"

namespace sph::render {

void write_vtp(const Particles& particles, const std::filesystem::path& file) {
    const auto n = static_cast<vtkIdType>(particles.size());
    // Filled through the arrays' own memory rather than a virtual call per value (at 102,400
    // particles most of a file's time is elsewhere: VTK's copies of the appended data and the
    // write, 160 ms against 167 ms before).
    vtkNew<vtkDoubleArray> coordinates, velocity, speed, density, pressure;
    vtkNew<vtkTypeInt64Array> id, offsets, connectivity;
    for (vtkDataArray* vectors : {static_cast<vtkDataArray*>(coordinates.Get()), static_cast<vtkDataArray*>(velocity.Get())}) {
        vectors->SetNumberOfComponents(3);
        vectors->SetNumberOfTuples(n);
    }
    for (auto* array : {speed.Get(), density.Get(), pressure.Get()}) array->SetNumberOfTuples(n);
    id->SetNumberOfTuples(n);
    connectivity->SetNumberOfTuples(n);
    offsets->SetNumberOfTuples(n + 1);
    double* xyz = coordinates->GetPointer(0);
    double* uvw = velocity->GetPointer(0);
    for (vtkIdType i = 0; i < n; ++i) {
        xyz[3 * i] = particles.x[i];
        xyz[3 * i + 1] = particles.y[i];
        xyz[3 * i + 2] = 0.0;
        uvw[3 * i] = particles.vx[i];
        uvw[3 * i + 1] = particles.vy[i];
        uvw[3 * i + 2] = 0.0;
        speed->GetPointer(0)[i] = std::hypot(particles.vx[i], particles.vy[i]);
        connectivity->GetPointer(0)[i] = i;  // one vertex cell per particle
        offsets->GetPointer(0)[i] = i;
    }
    offsets->GetPointer(0)[n] = n;
    std::copy(particles.rho.begin(), particles.rho.end(), density->GetPointer(0));
    std::copy(particles.p.begin(), particles.p.end(), pressure->GetPointer(0));
    std::copy(particles.id.begin(), particles.id.end(), id->GetPointer(0));
    velocity->SetName("velocity");
    speed->SetName("speed");
    density->SetName("density");
    pressure->SetName("pressure");
    id->SetName("id");
    coordinates->SetName("Points");  // the name vtkPoints gives its own array
    vtkNew<vtkPoints> points;
    points->SetData(coordinates);
    vtkNew<vtkCellArray> vertices;
    vertices->SetData(offsets, connectivity);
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
