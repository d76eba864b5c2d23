#pragma once
// A scene: everything a case file (and the command line over it) says about one run.
// Plain data; the loader in src/config.cpp is the only code that fills it from text.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sph {

/// The physical and numerical parameters of model.md, SI units.
struct ModelParams {
    double k = 2000.0;     ///< gas constant of the equation of state [m^2/s^2]
    double rho0 = 1000.0;  ///< resting density [kg/m^3]
    double mu = 1.0;       ///< viscosity [Pa s]
    double g = 9.81;       ///< gravitational acceleration, towards -y [m/s^2]
    double h = 0.01;       ///< kernel support radius [m]
    double e = 0.5;        ///< coefficient of restitution at the walls [-]
    double dt = 1e-4;      ///< time step [s]
    double T = 2.0;        ///< total integration time [s]
};

/// round(T / dt): the number of steps a run takes.
long step_count(const ModelParams& params);

enum class WallMode {
    clamp,     ///< model.md step 8: put back on the wall, normal velocity times -e
    approach,  ///< the original report's variant: reverse and damp when within h and approaching
    none,      ///< no walls (free space), for tests of the pair terms alone
};

struct Terms {
    bool pressure = true;
    bool viscosity = true;
    bool gravity = true;
};

/// Axis-aligned block [x0, x1] x [y0, y1] filled on a grid (model.md, "Grid block").
struct GridBlock {
    double x0, x1, y0, y1;
};

/// Disc of radius r centred at (cx, cy) filled on a grid (model.md, "Grid disc").
struct GridDisc {
    double cx, cy, r;
};

struct ParticleSources {
    std::vector<std::array<double, 2>> points;
    std::vector<GridBlock> blocks;
    std::vector<GridDisc> discs;
    double spacing = 0.0;    ///< grid spacing [m]; 0 means "use h"
    double noise = 0.0;      ///< amplitude of the initial noise as a fraction of the spacing
    std::uint64_t seed = 0;  ///< key of the counter-based noise generator
    /// Initial velocity given to every particle [m/s].
    std::array<double, 2> velocity = {0.0, 0.0};
};

struct Outputs {
    bool energy = true;       ///< energy.txt
    bool positions = true;    ///< output.txt
    bool energy_plot = true;  ///< energy.png at the end (needs VTK; skipped with a warning without)
    bool vtp = true;          ///< vtp/particles_NNNNNN.vtp and particles.pvd, every frame_every steps
    bool frames = true;       ///< frames/frame_NNNNNN.png, every frame_every steps
};

/// How the time step is chosen.
enum class DtMode {
    fixed,     ///< dt as given (model.md); a one-time warning when it exceeds a stability bound
    adaptive,  ///< the smallest stability limit times its coefficient; dt is then the output interval
};

/// The time-integration scheme.
enum class Scheme {
    coursework,    ///< model.md: viscosity from half-step velocities, walls clamp at the wall line
    second_order,  ///< viscosity from velocities predicted to the whole step, walls reflect at the crossing
};

struct Stepping {
    DtMode mode = DtMode::fixed;
    /// Adaptive mode: the largest step [s]; 0 means no bound but the output interval dt.
    double dt_max = 0.0;
    Scheme scheme = Scheme::coursework;
    /// Blow-up thresholds: a speed beyond blow_up_speed times the reference speed (the sound speed,
    /// at least the speed of a fall across the box, the initial speed or 1 m/s: reference_speed in
    /// time_step.hpp) or a density beyond blow_up_density times rho0
    /// stops the run. Defaults from the stability map (docs/stability.md); infinity disables.
    double blow_up_speed = 3.0, blow_up_density = 50.0;
};

/// The field that colours the particles of the frames.
enum class ColorField { speed, density, pressure };

/// How frames look and how often they come. Frames and .vtp files exist only when frame_every > 0.
struct Visuals {
    long frame_every = 0;  ///< steps between snapshots (frames and .vtp); 0 means none
    ColorField color_by = ColorField::speed;
    /// Colour range [lo, hi] in the field's units, fixed for the run; lo == hi means "from the scene".
    std::array<double, 2> color_range = {0.0, 0.0};
    int width = 1024, height = 1024;   ///< frame size [pixels]
    bool refresh_energy_plot = false;  ///< redraw energy.png at every frame, not only at the end

    bool snapshots() const { return frame_every > 0; }
};

struct Scene {
    std::string name;         ///< used for the default output folder and reports
    std::string source_file;  ///< the case file it was read from (empty if none)
    ModelParams params;
    WallMode walls = WallMode::clamp;
    Terms terms;
    Stepping stepping;
    ParticleSources particles;
    Outputs outputs;
    Visuals visuals;
};

const char* to_string(WallMode mode);
const char* to_string(ColorField field);
const char* to_string(DtMode mode);
const char* to_string(Scheme scheme);
/// The unit of a colour field, for colour bars: "m/s", "kg/m^3", "Pa".
const char* unit_of(ColorField field);

}  // namespace sph
