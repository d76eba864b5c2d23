// Walls of dummy particles in the .vtp series: their fixed particles as the series' part 2.
#include <gtest/gtest.h>

#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <regex>

#include "../command.hpp"
#include "run_files.hpp"
#include "sph/io/run_config.hpp"
#include "sph/model/boundary_particles.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::read_file;
using sph::testing::RenderCli;
using sph::testing::Result;

TEST_F(RenderCli, WallsOfDummyParticlesAreTheSeriesThirdPart) {
    const fs::path out = dir_ / "water-column";
    const Result result = run(SPH_VIS_EXECUTABLE, {"--case", "water-column", "--T", "0.002", "--frame-every", "10",
                                                   "--outputs", "vtp", "--quiet", "--output", out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    // Steps 0, 10, ..., 40: each time lists the particles, the box and the walls' particles.
    const std::string pvd = read_file(out / "particles.pvd");
    const std::regex wall_particles(R"(part="2" file="boundary.vtp")");
    EXPECT_EQ(sph::testing::count_matches(pvd, wall_particles), 5);
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName((out / "boundary.vtp").c_str());
    reader->Update();
    vtkPolyData* walls = reader->GetOutput();
    // The particles the run's walls are made of, point for point.
    const sph::Scene scene = sph::load_run_config({"--case", "water-column"}).scene;
    const sph::BoundaryParticles expected = sph::boundary_particles_of(scene);
    ASSERT_EQ(walls->GetNumberOfPoints(), static_cast<vtkIdType>(expected.size()));
    EXPECT_EQ(walls->GetNumberOfVerts(), static_cast<vtkIdType>(expected.size()));
    for (vtkIdType k = 0; k < walls->GetNumberOfPoints(); ++k) {
        double point[3];
        walls->GetPoint(k, point);
        EXPECT_EQ(point[0], expected.x()[static_cast<std::size_t>(k)]);
        EXPECT_EQ(point[1], expected.y()[static_cast<std::size_t>(k)]);
    }
    // Three layers of the spacing 0.005 m, on and outside the unit box's sides.
    double bounds[6];
    walls->GetBounds(bounds);
    EXPECT_NEAR(bounds[0], -0.01, 1e-12);
    EXPECT_NEAR(bounds[1], 1.01, 1e-12);
    EXPECT_NEAR(bounds[2], -0.01, 1e-12);
    EXPECT_NEAR(bounds[3], 1.01, 1e-12);
}

}  // namespace
