// Writes tests/data/oracle_energies.txt: the energies of the dam break, the block drop and the
// droplet, with every default of their case files, every 10 steps to T = 0.1, from the all-pairs
// oracle run of oracle.hpp. T = 0.1 ends before the flows turn chaotic, where round-off would
// grow until no two summation orders agree. test_oracle_references.cpp holds the grid code to it.
// Not a test (it takes about 15 s): run it by hand when model.md or the case files' defaults
// change, and commit what it writes.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "oracle.hpp"
#include "sph/io/run_config.hpp"

namespace {

constexpr const char* scenes[] = {"dam-break", "block-drop", "droplet"};
constexpr const char* end_time = "0.1";
constexpr long every = 10;

void write_line(std::FILE* out, const std::string& scene, const sph::oracle::Run& run) {
    const sph::oracle::Energies e = run.energies();
    std::fprintf(out, "%s %ld %.17g %.17g %.17g %.17g\n", scene.c_str(), run.steps_done(), run.time(), e.kinetic,
                 e.potential, e.total);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUTPUT_FILE\n", argv[0]);
        return 2;
    }
    std::FILE* out = std::fopen(argv[1], "w");
    if (!out) {
        std::perror(argv[1]);
        return 1;
    }
    try {
        std::fprintf(out,
                     "# Energies of dam-break, block-drop and droplet (every default of their case files but T = %s:\n"
                     "# dt = 1e-4, 1000 steps) every %ld steps, from the all-pairs oracle run of tests/oracle.hpp,\n"
                     "# written from model.md independently of src/ (oracle::Run; sums in id order, long double).\n"
                     "# Step 0 is the initial state after the mass rescaling.\n"
                     "# Made by tests/make_oracle_references.cpp; regenerate with\n"
                     "#   cmake --build --preset release-core --target sph-oracle-references && "
                     "build/release-core/tests/sph-oracle-references tests/data/oracle_energies.txt\n"
                     "# Columns: scene step t Ek Ep Et [J per m of depth], 17 significant digits.\n",
                     end_time, every);
        for (const std::string scene : scenes) {
            const auto start = std::chrono::steady_clock::now();
            const sph::Scene setup = sph::load_run_config({"--case", scene, "--T", end_time}).scene;
            const long steps = std::lround(setup.params.T / setup.params.dt);  // model.md: round(T / dt)
            sph::oracle::Run run(setup);
            write_line(out, scene, run);
            while (run.steps_done() < steps) {
                run.step();
                if (run.steps_done() % every == 0) write_line(out, scene, run);
            }
            const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
            std::printf("%s: %zu particles, %ld steps, %.1f s\n", scene.c_str(), run.particles().size(), steps,
                        took.count());
        }
    } catch (const std::exception& error) {
        std::fprintf(stderr, "%s\n", error.what());
        std::fclose(out);
        return 1;
    }
    return std::fclose(out) == 0 ? 0 : 1;
}
