#pragma once
// Where this process can render. A VTK built with OSMesa renders with no display at all; Debian's
// VTK renders through X, so without a usable display a private Xvfb is started for the run (on the
// first free display from :10, out of the way of hwloc's probe of :0 to :9; no TCP; a cookie that
// the server reads from a file in memory, never on disk, and that the run's clients present from
// memory) and stopped
// when this object goes, when the process is interrupted by a signal, or when it dies (the server
// gets SIGTERM from the kernel).

#include <sys/types.h>
#include <memory>
#include <string>

namespace sph::render {

/// Keeps an X connection's loss from ending the process: Xlib's default is to print "X connection
/// broken" and exit, in the middle of the run's files. Given a render window's display (its
/// generic display id; ignored without X), a lost server is then only remembered, and the
/// render calls that follow fail through throw_if_display_lost. Call on the thread that renders.
void survive_display_loss(void* display);
/// Asks the server of a watched display for a reply, so that its loss is known even when rendering
/// itself sends nothing to it (frames are drawn in the process and read back, never shown).
void check_display(void* display);
/// Throws std::runtime_error naming the display when an X connection watched by
/// survive_display_loss was lost.
void throw_if_display_lost();
/// Whether it was: windows on it cannot be closed then (Xlib would wait for the server forever).
bool display_was_lost();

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
