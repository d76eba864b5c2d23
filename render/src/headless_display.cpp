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

// Starts Xvfb, which writes its display number to `ready` once it accepts clients.
pid_t start_xvfb(const std::string& xvfb, int width, int height, int& display_number) {
    int ready[2];
    if (pipe(ready) != 0) throw CannotRender("cannot start Xvfb: " + std::string(std::strerror(errno)));
    const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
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
        execl(xvfb.c_str(), "Xvfb", "-displayfd", fd.c_str(), "-nolisten", "tcp", "-screen", "0", screen.c_str(),
              static_cast<char*>(nullptr));
        _exit(127);
    }
    close(ready[1]);
    std::string number;
    pollfd wait{ready[0], POLLIN, 0};
    char buffer[16];
    while (number.find('\n') == std::string::npos && poll(&wait, 1, 10000) > 0) {
        const ssize_t got = read(ready[0], buffer, sizeof buffer);
        if (got <= 0) break;
        number.append(buffer, static_cast<std::size_t>(got));
    }
    close(ready[0]);
    if (number.find('\n') == std::string::npos) {
        kill(child, SIGTERM);
        waitpid(child, nullptr, 0);
        throw CannotRender("Xvfb (" + xvfb + ") did not start within 10 s: pass --frame-every 0 to run without frames");
    }
    display_number = std::stoi(number);
    return child;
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
