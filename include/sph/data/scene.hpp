#pragma once
// A scene: everything a case file (and the command line over it) says about one run.
// Plain data; the scene reader (src/io/scene_reader.cpp) fills it from text, and the words of its
// enumerations are in names.hpp.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sph/data/domain.hpp"
#include "sph/data/enum_set.hpp"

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

/// How walls of dummy particles act on the fluid's velocity.
enum class WallSlip {
    free_slip,  ///< no viscous force from the walls; at rest for the artificial viscosity
    no_slip,    ///< the fluid's velocity mirrored in the walls (Adami, Hu & Adams 2012, eq. 22)
};

/// How the consistent model knows a particle's density.
enum class DensityMode {
    /// The continuity equation, whose diffusive term delta can smooth it (delta-SPH): every particle
    /// starts at rho0, a particle of the free surface too.
    continuity,
    /// The kernel sum of the particles around, short of rho0 at a free surface (pressure held at 0 there).
    summation,
};

/// Which physics the step computes.
enum class Model {
    coursework,  ///< model.md, to the bit: the default
    consistent,  ///< standard weakly compressible SPH (consistent_model.hpp): Wendland C2, Tait, symmetric pressure
};

/// The consistent model's own parameters; the coursework model ignores them.
struct ConsistentParams {
    /// Speed of sound of Tait's equation [m/s]; 0 means 10 times the largest speed of the scene's
    /// fall or throw (resolved_sound_speed in consistent_model.hpp).
    double c0 = 0.0;
    /// Monaghan's artificial viscosity alpha [-]; 0 constructs no artificial viscosity.
    double alpha = 0.01;
    /// Added to every pressure [Pa]: a positive one keeps the particles of a confined flow apart.
    double background_pressure = 0.0;
    WallSlip wall_slip = WallSlip::free_slip;
    DensityMode density = DensityMode::continuity;
    /// The delta-SPH density diffusion (Molteni & Colagrossi 2009) [-]; 0 constructs none. Only with
    /// continuity density; the scene reader sets 0 for density = summation unless delta is given.
    double delta = 0.1;
    /// The smoothing length per particle spacing [-] (DualSPHysics' coefh times sqrt(2) in 2-D).
    /// 1.3, the default, gives about 21 neighbours; more neighbours make the kernel sums more exact
    /// on particles out of their lattice, at a cost that grows with the square of the ratio.
    double smoothing_ratio = 1.3;
};

/// round(T / dt): the number of steps a run takes.
long step_count(const ModelParams& params);

enum class WallMode {
    clamp,     ///< model.md step 8: put back on the wall, normal velocity times -e
    approach,  ///< the original report's variant: reverse and damp when within h and approaching
    none,      ///< no walls (free space), for tests of the pair terms alone
    dummy_particles,  ///< consistent model: layers of fixed particles (boundary_particles.hpp), a clamp half a spacing inside as a backstop
};


/// The force terms of model.md (steps 3 to 5). A term the scene does not list is not constructed.
enum class Term { pressure, viscosity, gravity };
constexpr unsigned term_count = 3;
using Terms = EnumSet<Term>;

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

/// The files a run writes; an output the scene does not list is not constructed.
enum class Output {
    energy,       ///< energy.txt
    positions,    ///< output.txt
    energy_plot,  ///< energy.png at the end (needs VTK; skipped with a warning without)
    vtp,          ///< vtp/particles_NNNNNN.vtp and particles.pvd, every frame_every output times
    frames,       ///< frames/frame_NNNNNN.png, every frame_every output times
    diagnostics,  ///< diagnostics.csv: the step, its limits, the largest density deviation and speed
};
using Outputs = EnumSet<Output>;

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
    /// time_step.hpp), a density beyond blow_up_density times rho0, or E_k + E_p grown above its
    /// value after step 1 plus the elastic energy then by more than blow_up_energy times the energy
    /// scale stops the run. Defaults from the stability map (docs/stability.md); infinity disables.
    double blow_up_speed = 3.0, blow_up_density = 50.0, blow_up_energy = 0.02;
};

/// The field that colours the particles of the frames.
enum class ColorField { speed, density, pressure };
/// The colours of the frames: viridis and inferno (perceptually uniform, matplotlib's), Moreland's
/// cool-to-warm diverging map (for pressure about zero), grey.
enum class ColorMap { viridis, inferno, coolwarm, grey };

/// How frames look and how often they come. Frames and .vtp files exist only when frame_every > 0.
struct Visuals {
    long frame_every = 0;  ///< steps between snapshots (frames and .vtp); 0 means none
    ColorField color_by = ColorField::speed;
    ColorMap colormap = ColorMap::viridis;
    /// Colour range [lo, hi] in the field's units, fixed for the run; lo == hi means "from the scene".
    std::array<double, 2> color_range = {0.0, 0.0};
    int width = 1024, height = 1024;   ///< frame size [pixels]; a case's default height fits its box
    bool refresh_energy_plot = false;  ///< redraw energy.png at every frame, not only at the end
    bool antialias = false;            ///< smooth the frames' edges (FXAA), at a cost per frame
    bool plot_elastic_energy = false;  ///< energy.png gets a fourth curve: the equation of state's stored energy

    bool snapshots() const { return frame_every > 0; }
};

struct Scene {
    std::string name;         ///< used for the default output folder and reports
    std::string source_file;  ///< the case file it was read from (empty if none)
    Model model = Model::coursework;
    ModelParams params;
    ConsistentParams consistent;
    Domain box;  ///< the walls
    WallMode walls = WallMode::clamp;
    Terms terms{Term::pressure, Term::viscosity, Term::gravity};
    Stepping stepping;
    ParticleSources particles;
    Outputs outputs{Output::energy, Output::positions, Output::energy_plot, Output::vtp, Output::frames};
    Visuals visuals;
    /// Output times between checkpoints (and one of the final state); 0: only when stopped.
    long checkpoint_every = 0;
    /// Particles that leave the box are removed and the run goes on (with walls = none, the way
    /// DualSPHysics excludes them); false: they stay wherever they go.
    bool exclude = false;
};

}  // namespace sph
