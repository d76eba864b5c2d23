#pragma once
// Reference energy tables in tests/data: lines `scene step t Ek Ep Et`, `#` for comments. Test
// code only.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace sph::testing {

struct EnergyRow {
    long step;
    double kinetic, potential, total;
};

/// The rows of `file`, by scene, in the file's order.
inline std::map<std::string, std::vector<EnergyRow>> read_energy_table(const std::filesystem::path& file) {
    std::ifstream in(file);
    EXPECT_TRUE(in) << "missing " << file;
    std::map<std::string, std::vector<EnergyRow>> rows;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        std::string scene;
        EnergyRow row{};
        double t = 0;
        fields >> scene >> row.step >> t >> row.kinetic >> row.potential >> row.total;
        EXPECT_TRUE(fields) << file << ": malformed line: " << line;
        rows[scene].push_back(row);
    }
    return rows;
}

}  // namespace sph::testing
