#pragma once
// What the render checks share: scratch files, PNGs read back through VTK's own reader, colour
// distances, and the four-particle frame whose colours are known.

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>
#include <unistd.h>

#include "sph/render/frame_renderer.hpp"
#include "sph/render/png_file.hpp"

namespace sph::render {

namespace fs = std::filesystem;

inline fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("sph-render-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir / name;
}

// A PNG as RGB rows from the top.
struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
    std::array<int, 3> at(int column, int row) const {
        const auto* p = &rgb[3 * (static_cast<std::size_t>(row) * width + column)];
        return {p[0], p[1], p[2]};
    }
};

inline Image read_png(const fs::path& file) {
    vtkNew<vtkPNGReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkImageData* data = reader->GetOutput();
    int dims[3];
    data->GetDimensions(dims);
    Image image{dims[0], dims[1], {}};
    const int components = data->GetNumberOfScalarComponents();
    image.rgb.resize(3 * static_cast<std::size_t>(dims[0]) * dims[1]);
    for (int row = 0; row < dims[1]; ++row) {
        for (int column = 0; column < dims[0]; ++column) {
            // VTK images count rows from the bottom.
            const auto* p = static_cast<unsigned char*>(data->GetScalarPointer(column, dims[1] - 1 - row, 0));
            for (int c = 0; c < 3; ++c) image.rgb[3 * (static_cast<std::size_t>(row) * dims[0] + column) + c] = p[c];
        }
    }
    EXPECT_GE(components, 3);
    return image;
}

inline std::array<int, 3> to_bytes(const double rgb[3]) {
    return {static_cast<int>(std::lround(255 * rgb[0])), static_cast<int>(std::lround(255 * rgb[1])),
            static_cast<int>(std::lround(255 * rgb[2]))};
}

inline int distance(const std::array<int, 3>& a, const std::array<int, 3>& b) {
    return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

// Four particles at speeds 0, 1, 2 and 3 m/s over a fixed range [0, 3], h = 0.05.
inline Particles four_particles() {
    Particles p;
    p.resize(4);
    const double x[] = {0.25, 0.5, 0.75, 0.4}, y[] = {0.3, 0.55, 0.2, 0.85}, speed[] = {0.0, 1.0, 2.0, 3.0};
    for (std::size_t i = 0; i < 4; ++i) {
        p.x[i] = x[i];
        p.y[i] = y[i];
        p.vx[i] = speed[i];
        p.vy[i] = 0.0;
        p.rho[i] = 1000.0;
        p.id[i] = static_cast<std::int64_t>(i);
    }
    return p;
}

inline const FrameStyle four_style{ColorField::speed, {0.0, 3.0}, 400, 400, 0.05, "four particles", Domain{}};

// The frame as the run writes it: read back, encoded, written.
inline void write_frame(FrameRenderer& renderer, const fs::path& file) {
    RgbImage image;
    renderer.read_pixels(image);
    write_png(encode_png(image), file);
}

inline fs::path render_four(FrameRenderer& renderer) {
    renderer.render(four_particles(), 0.25);
    const fs::path file = scratch("four.png");
    write_frame(renderer, file);
    return file;
}

}  // namespace sph::render
