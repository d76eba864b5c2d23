#include "sph/render/vtp_series.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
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

void write_vtp(const Particles& particles, double time, const std::filesystem::path& file) {
    const std::size_t n = particles.size();
    const auto count = static_cast<vtkIdType>(n);
    // Filled through their pointers: per-value calls (virtual in VTK's arrays) were a quarter of
    // the file's time at 102,400 particles.
    vtkNew<vtkDoubleArray> coordinates, velocity, speed, density, pressure;
    vtkNew<vtkTypeInt64Array> id;
    vtkNew<vtkIdTypeArray> offsets, connectivity;
    coordinates->SetNumberOfComponents(3);
    velocity->SetNumberOfComponents(3);
    double* xyz = coordinates->WritePointer(0, 3 * count);
    double* v = velocity->WritePointer(0, 3 * count);
    double* s = speed->WritePointer(0, count);
    vtkIdType* ends = offsets->WritePointer(0, count + 1);
    vtkIdType* point_of_cell = connectivity->WritePointer(0, count);
    ends[0] = 0;
    for (std::size_t i = 0; i < n; ++i) {
        xyz[3 * i] = particles.x[i];
        xyz[3 * i + 1] = particles.y[i];
        xyz[3 * i + 2] = 0.0;
        v[3 * i] = particles.vx[i];
        v[3 * i + 1] = particles.vy[i];
        v[3 * i + 2] = 0.0;
        s[i] = std::hypot(particles.vx[i], particles.vy[i]);
        point_of_cell[i] = static_cast<vtkIdType>(i);  // one vertex cell per particle
        ends[i + 1] = static_cast<vtkIdType>(i + 1);
    }
    std::copy(particles.rho.begin(), particles.rho.end(), density->WritePointer(0, count));
    std::copy(particles.p.begin(), particles.p.end(), pressure->WritePointer(0, count));
    std::copy(particles.id.begin(), particles.id.end(), id->WritePointer(0, count));
    velocity->SetName("velocity");
    speed->SetName("speed");
    density->SetName("density");
    pressure->SetName("pressure");
    id->SetName("id");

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
    vtkNew<vtkDoubleArray> time_value;
    time_value->SetName("TimeValue");
    time_value->InsertNextValue(time);
    cloud->GetFieldData()->AddArray(time_value);
    cloud->GetPointData()->SetActiveScalars("speed");
    cloud->GetPointData()->SetActiveVectors("velocity");

    vtkNew<StreamedWriter<vtkXMLPolyDataWriter>> writer;
    writer->SetInputData(cloud);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();   // raw binary, not base64
    writer->SetCompressorTypeToLZ4();  // a quarter of zlib's time at 10^5 particles; ParaView reads both
    write_whole(*writer, file);
}

void make_wall_band(const Domain& box, double h, double thickness, double z, vtkPolyData* band) {
    const double in = 0.5 * h, out = std::max(0.0, thickness - in);
    vtkNew<vtkPoints> corners;
    // Outer corners 0-3 and inner corners 4-7, counter-clockwise from the lower left; d is how
    // far out of the box a ring of corners lies.
    for (const double d : {out, -in}) {
        corners->InsertNextPoint(box.x0 - d, box.y0 - d, z);
        corners->InsertNextPoint(box.x1 + d, box.y0 - d, z);
        corners->InsertNextPoint(box.x1 + d, box.y1 + d, z);
        corners->InsertNextPoint(box.x0 - d, box.y1 + d, z);
    }
    vtkNew<vtkCellArray> sides;
    for (vtkIdType side = 0; side < 4; ++side) {
        const vtkIdType next = (side + 1) % 4, quad[4] = {side, next, 4 + next, 4 + side};
        sides->InsertNextCell(4, quad);
    }
    band->SetPoints(corners);
    band->SetPolys(sides);
}

void write_box_vtp(const Domain& box, double h, const std::filesystem::path& file) {
    vtkNew<vtkPolyData> band;
    make_wall_band(box, h, 0.0, 0.0, band);
    vtkNew<StreamedWriter<vtkXMLPolyDataWriter>> writer;
    writer->SetInputData(band);
    writer->SetDataModeToAscii();  // eight points: readable as it is
    write_whole(*writer, file);
}

void write_boundary_vtp(const std::vector<double>& x, const std::vector<double>& y, const std::filesystem::path& file) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(static_cast<vtkIdType>(x.size()));
    vtkNew<vtkCellArray> vertices;
    for (std::size_t k = 0; k < x.size(); ++k) {
        points->SetPoint(static_cast<vtkIdType>(k), x[k], y[k], 0.0);
        const vtkIdType id = static_cast<vtkIdType>(k);
        vertices->InsertNextCell(1, &id);
    }
    vtkNew<vtkPolyData> walls;
    walls->SetPoints(points);
    walls->SetVerts(vertices);
    vtkNew<StreamedWriter<vtkXMLPolyDataWriter>> writer;
    writer->SetInputData(walls);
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
        for (std::size_t part = 0; part < static_files_.size(); ++part) {
            text += "    <DataSet timestep=\"";
            append_number(text, t);
            text += "\" group=\"\" part=\"" + std::to_string(part + 1) + "\" file=\"" + static_files_[part] + "\"/>\n";
        }
    }
    text += "  </Collection>\n</VTKFile>\n";
    write_atomically(file_, text);
}

}  // namespace sph::render
