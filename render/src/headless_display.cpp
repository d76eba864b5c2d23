#include "sph/render/headless_display.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vtkRenderingOpenGLConfigure.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "sph/io/visual_outputs.hpp"

#ifndef VTK_OPENGL_HAS_OSMESA
#include <X11/Xlib.h>
#endif

namespace sph::render {
namespace {

#ifndef VTK_OPENGL_HAS_OSMESA
// The running server, for the signal handlers: they may only touch lock-free atomics.
std::atomic<pid_t> running_server{0};

extern "C" void stop_server_and_reraise(int signal_number) {
    const pid_t server = running_server.exchange(0);
    if (server > 0) kill(server, SIGTERM);
    ::signal(signal_number, SIG_DFL);
    ::raise(signal_number);
}

bool display_works(const char* name) {
    if (name == nullptr || *name == '\0') return false;
    Display* display = XOpenDisplay(name);
    if (display == nullptr) return false;
    XCloseDisplay(display);
    return true;
}

// The displays our Xvfb may take. Not :0 to :9: hwloc, which every mpirun on the machine loads,
// opens each of those to look for NVIDIA GPUs (its GL plugin). A server of ours there gets such a
// passing client at any time: when that client leaves, the server resets and drops our clients
// that are still connecting; and when our server stops while the client is there, Xlib ends that
// mpirun with "X connection to :0 broken".
constexpr int first_display = 10, last_display = 99;

// Starts Xvfb on display `number`, which writes the number to `ready` once it accepts clients.
// Returns its process id, or 0 when it ended without starting: the display is taken.
pid_t start_xvfb_on(const std::string& xvfb, const std::string& screen, int number) {
    int ready[2];
    if (pipe(ready) != 0) throw CannotRender("cannot start Xvfb: " + std::string(std::strerror(errno)));
    std::string display(":");  // built in two steps: GCC 12 warns falsely (-Wrestrict) on ":" + string
    display += std::to_string(number);
    const std::string fd = std::to_string(ready[1]);
    const pid_t parent = getpid();
    const pid_t child = fork();
    if (child < 0) throw CannotRender("cannot start Xvfb: " + std::string(std::strerror(errno)));
    if (child == 0) {
        // Dies with sph-vis, however sph-vis ends.
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(1);
        close(ready[0]);
        const int quiet = open("/dev/null", O_WRONLY);
        dup2(quiet, STDOUT_FILENO);
        dup2(quiet, STDERR_FILENO);
        // -noreset: by default the server resets when its last client leaves, and a reset drops
        // the clients that are still connecting, such as the render thread's while the check in
        // prepare() closes its own connection.
        execl(xvfb.c_str(), "Xvfb", display.c_str(), "-displayfd", fd.c_str(), "-noreset", "-nolisten", "tcp",
              "-screen", "0", screen.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    close(ready[1]);
    std::string written;
    bool ended = false;
    pollfd wait{ready[0], POLLIN, 0};
    char buffer[16];
    while (written.find('\n') == std::string::npos && poll(&wait, 1, 10000) > 0) {
        const ssize_t got = read(ready[0], buffer, sizeof buffer);
        if (got <= 0) {
            ended = got == 0;
            break;
        }
        written.append(buffer, static_cast<std::size_t>(got));
    }
    close(ready[0]);
    if (written.find('\n') != std::string::npos) return child;
    if (!ended) {
        kill(child, SIGTERM);
        waitpid(child, nullptr, 0);
        throw CannotRender("Xvfb (" + xvfb + ") did not start within 10 s: pass --frame-every 0 to run without frames");
    }
    int status = 0;
    waitpid(child, &status, 0);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) throw CannotRender("cannot run Xvfb (" + xvfb + ")");
    return 0;
}

// Starts Xvfb on the first free display of ours, given in `display_number`.
pid_t start_xvfb(const std::string& xvfb, int width, int height, int& display_number) {
    const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
    for (int number = first_display; number <= last_display; ++number) {
        if (const pid_t server = start_xvfb_on(xvfb, screen, number); server > 0) {
            display_number = number;
            return server;
        }
    }
    throw CannotRender("Xvfb (" + xvfb + ") started on none of the displays :" + std::to_string(first_display) +
                       " to :" + std::to_string(last_display) + ": pass --frame-every 0 to run without frames");
}
#endif

}  // namespace

std::string find_program(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        const auto candidate = std::filesystem::path(dir.empty() ? "." : dir) / program;
        if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    return "";
}

std::unique_ptr<HeadlessDisplay> HeadlessDisplay::prepare(int width, int height) {
#ifdef VTK_OPENGL_HAS_OSMESA
    (void)width;
    (void)height;
    return std::unique_ptr<HeadlessDisplay>(new HeadlessDisplay("osmesa", 0));
#else
    if (display_works(std::getenv("DISPLAY"))) {
        return std::unique_ptr<HeadlessDisplay>(
            new HeadlessDisplay("x display " + std::string(std::getenv("DISPLAY")), 0));
    }
    const std::string xvfb = find_program("Xvfb");
    if (xvfb.empty()) {
        throw CannotRender(
            "frames need a display: this VTK renders through X, there is no usable DISPLAY and no Xvfb "
            "(install the xvfb package, or use a VTK built with OSMesa: scripts/build-osmesa-vtk.sh), "
            "or pass --frame-every 0");
    }
    int number = 0;
    const pid_t server = start_xvfb(xvfb, width, height, number);
    std::string name(":");  // built in two steps: GCC 12 warns falsely (-Wrestrict) on ":" + string
    name += std::to_string(number);
    running_server = server;
    for (const int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) ::signal(signal_number, stop_server_and_reraise);
    setenv("DISPLAY", name.c_str(), 1);
    auto display = std::unique_ptr<HeadlessDisplay>(new HeadlessDisplay("xvfb " + name, server));
    if (!display_works(name.c_str())) throw CannotRender("Xvfb started on " + name + " but does not accept clients");
    return display;
#endif
}

HeadlessDisplay::~HeadlessDisplay() {
#ifndef VTK_OPENGL_HAS_OSMESA
    if (server_ > 0) {
        running_server = 0;
        kill(server_, SIGTERM);
        waitpid(server_, nullptr, 0);
    }
#endif
}

}  // namespace sph::render
