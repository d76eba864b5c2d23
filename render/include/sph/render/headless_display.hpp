#pragma once
// Where this process can render. A VTK built with OSMesa renders with no display at all; Debian's
// VTK renders through X, so without a usable display a private Xvfb is started for the run (on the
// first free display from :10, out of the way of hwloc's probe of :0 to :9; no TCP) and stopped
// when this object goes, when the process is interrupted by a signal, or when it dies (the server
// gets SIGTERM from the kernel).

#include <sys/types.h>
#include <memory>
#include <string>

namespace sph::render {

/// The full path of `program` on the PATH, or "" when it is not there.
std::string find_program(const std::string& program);

class HeadlessDisplay {
public:
    /// Finds or makes a way to render frames up to width x height pixels. Throws CannotRender
    /// (sph/visual_outputs.hpp) with what to install when there is none.
    static std::unique_ptr<HeadlessDisplay> prepare(int width, int height);
    ~HeadlessDisplay();
    HeadlessDisplay(const HeadlessDisplay&) = delete;
    HeadlessDisplay& operator=(const HeadlessDisplay&) = delete;

    /// "osmesa", "x display :0" or "xvfb :10".
    const std::string& mode() const { return mode_; }
    /// The process id of the Xvfb this object started, or 0.
    pid_t server() const { return server_; }

private:
    HeadlessDisplay(std::string mode, pid_t server) : mode_(std::move(mode)), server_(server) {}
    std::string mode_;
    pid_t server_;  // the Xvfb this process started, or 0
};

}  // namespace sph::render
