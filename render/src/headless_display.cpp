#include "sph/render/headless_display.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vtkRenderingOpenGLConfigure.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>
#include <stdexcept>

#include "sph/io/visual_outputs.hpp"

#ifndef VTK_OPENGL_HAS_OSMESA
#include <X11/Xauth.h>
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

constexpr char cookie_kind[] = "MIT-MAGIC-COOKIE-1";
using CookieSecret = std::array<char, 16>;

CookieSecret fresh_secret() {
    std::random_device random;
    CookieSecret secret;
    for (char& byte : secret) byte = static_cast<char>(random() & 0xff);
    return secret;
}

// `secret`, the cookie for display `number`, in a file that exists only in memory (memfd) and
// that the server reads through /dev/fd: the private server admits only clients that present it
// (Xvfb -auth), and there is no path on disk that another user could read, or replace with a
// cookie of theirs (the server reads its -auth file again whenever the file changes), and nothing
// that a run killed outright could leave behind. Returns the descriptor, closed on exec.
int cookie_in_memory(int number, const CookieSecret& secret) {
    const int fd = memfd_create("sph-vis-xauth", MFD_CLOEXEC);
    const int writing = fd >= 0 ? dup(fd) : -1;
    FILE* out = writing >= 0 ? fdopen(writing, "wb") : nullptr;
    if (out == nullptr) {
        const std::string why = std::strerror(errno);
        if (writing >= 0) close(writing);
        if (fd >= 0) close(fd);
        throw CannotRender("cannot make an X cookie: " + why);
    }
    std::string display = std::to_string(number);
    char address[] = "", name[sizeof cookie_kind];
    std::copy(std::begin(cookie_kind), std::end(cookie_kind), name);
    CookieSecret data = secret;
    Xauth entry{};
    entry.family = FamilyWild;  // any address: the server listens on local sockets only
    entry.address = address;
    entry.address_length = 0;
    entry.number = display.data();
    entry.number_length = static_cast<unsigned short>(display.size());
    entry.name = name;
    entry.name_length = static_cast<unsigned short>(sizeof name - 1);
    entry.data = data.data();
    entry.data_length = static_cast<unsigned short>(data.size());
    const bool written = XauWriteAuth(out, &entry) == 1;
    if (std::fclose(out) != 0 || !written) {
        close(fd);
        throw CannotRender("cannot write the X cookie");
    }
    return fd;
}

// Starts Xvfb on display `number` with the cookie in the memory file `cookie`; Xvfb writes the
// number to `ready` once it accepts clients. Returns its process id, or 0 when it ended without
// starting: the display is taken. fork, not posix_spawn: only a forked child can ask the kernel to
// stop it when sph-vis ends however it ends (PR_SET_PDEATHSIG); it calls only async-signal-safe
// functions between fork and exec, its arguments all made before the fork.
pid_t start_xvfb_on(const std::string& xvfb, const std::string& screen, int number, int cookie) {
    int ready[2];
    if (pipe(ready) != 0) throw CannotRender("cannot start Xvfb: " + std::string(std::strerror(errno)));
    std::string display(":");  // built in two steps: GCC 12 warns falsely (-Wrestrict) on ":" + string
    display += std::to_string(number);
    const std::string fd = std::to_string(ready[1]);
    const std::string cookie_file = "/dev/fd/" + std::to_string(cookie);
    const pid_t parent = getpid();
    const pid_t child = fork();
    if (child < 0) throw CannotRender("cannot start Xvfb: " + std::string(std::strerror(errno)));
    if (child == 0) {
        // Dies with sph-vis, however sph-vis ends.
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(1);
        // A process group of its own: Ctrl-C in the terminal stops the run (which then stops
        // the server), not the server under the run's frames.
        setpgid(0, 0);
        close(ready[0]);
        fcntl(cookie, F_SETFD, 0);  // the server keeps the cookie open: its -auth file
        const int quiet = open("/dev/null", O_WRONLY);
        dup2(quiet, STDOUT_FILENO);
        dup2(quiet, STDERR_FILENO);
        // -noreset: by default the server resets when its last client leaves, and a reset drops
        // the clients that are still connecting, such as the render thread's while the check in
        // prepare() closes its own connection.
        execl(xvfb.c_str(), "Xvfb", display.c_str(), "-displayfd", fd.c_str(), "-noreset", "-nolisten", "tcp",
              "-auth", cookie_file.c_str(), "-screen", "0", screen.c_str(), static_cast<char*>(nullptr));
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

void stop_xvfb(pid_t server) {
    kill(server, SIGTERM);
    waitpid(server, nullptr, 0);
}

// A private Xvfb that accepts our clients, on the first free display of ours.
struct StartedServer {
    pid_t pid = 0;
    int number = 0;
};

// Our clients present the cookie from memory (Xlib's XSetAuthorization), for every connection
// this process makes, VTK's included. A display that does not admit them is forgotten again.
bool display_admits(const std::string& name, CookieSecret secret) {
    char kind[sizeof cookie_kind];
    std::copy(std::begin(cookie_kind), std::end(cookie_kind), kind);
    XSetAuthorization(kind, static_cast<int>(sizeof kind - 1), secret.data(), static_cast<int>(secret.size()));
    if (display_works(name.c_str())) return true;
    XSetAuthorization(nullptr, 0, nullptr, 0);
    return false;
}

StartedServer start_xvfb(const std::string& xvfb, int width, int height) {
    const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
    int refused = 0;
    for (int number = first_display; number <= last_display; ++number) {
        const CookieSecret secret = fresh_secret();
        const int cookie = cookie_in_memory(number, secret);
        pid_t server = 0;
        try {
            server = start_xvfb_on(xvfb, screen, number, cookie);
        } catch (...) {
            close(cookie);
            throw;
        }
        close(cookie);  // the server has its own descriptor
        if (server == 0) continue;  // the display is taken
        std::string name(":");
        name += std::to_string(number);
        if (display_admits(name, secret)) return {server, number};
        // Started, yet refuses clients: it lost a race for the display with another server
        // starting at the same moment. The next number.
        stop_xvfb(server);
        if (++refused == 5) {
            throw CannotRender("Xvfb started on " + name + " and four displays before but accepted no client");
        }
    }
    throw CannotRender("Xvfb (" + xvfb + ") started on none of the displays :" + std::to_string(first_display) +
                       " to :" + std::to_string(last_display) + ": pass --frame-every 0 to run without frames");
}
#endif

#ifndef VTK_OPENGL_HAS_OSMESA
std::atomic<bool> display_lost{false};

extern "C" int remember_lost_display(Display*) {
    display_lost = true;
    return 0;
}

extern "C" void keep_running(Display*, void*) {
    display_lost = true;  // returning, rather than exiting, leaves the display marked dead
}
#endif

}  // namespace

void survive_display_loss(void* display) {
#ifndef VTK_OPENGL_HAS_OSMESA
    if (display == nullptr) return;
    // A server that dies while a request is being sent makes the write to its socket raise
    // SIGPIPE, whose default action ends the process without a word (exit 141, seen in the test
    // of a lost Xvfb). Ignored, the write fails instead, and Xlib calls the handler below.
    ::signal(SIGPIPE, SIG_IGN);
    XSetIOErrorHandler(remember_lost_display);  // instead of the message of the default handler
    XSetIOErrorExitHandler(static_cast<Display*>(display), keep_running, nullptr);
#else
    (void)display;
#endif
}

void check_display(void* display) {
#ifndef VTK_OPENGL_HAS_OSMESA
    // A round trip: a server that went away answers with the I/O error the handler above records.
    if (display != nullptr && !display_lost) XSync(static_cast<Display*>(display), False);
#else
    (void)display;
#endif
}

void throw_if_display_lost() {
#ifndef VTK_OPENGL_HAS_OSMESA
    if (display_lost) {
        const char* name = std::getenv("DISPLAY");
        throw std::runtime_error(std::string("the X server of the frames (") + (name != nullptr ? name : "?") +
                                 ") went away during the run");
    }
#endif
}

bool display_was_lost() {
#ifndef VTK_OPENGL_HAS_OSMESA
    return display_lost;
#else
    return false;
#endif
}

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
    // Mesa's software rasteriser (llvmpipe, under OSMesa and Xvfb alike) starts a thread per core
    // by default, which then compete with the solver and the frame encoders for the same cores:
    // rasterising on the render thread alone made the block drop with 401 frames 10 % faster on
    // 2 cores (4.69-4.76 s against 5.13-5.42 s). A value the user set is kept.
    setenv("LP_NUM_THREADS", "0", 0);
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
    const StartedServer server = start_xvfb(xvfb, width, height);
    std::string name(":");  // built in two steps: GCC 12 warns falsely (-Wrestrict) on ":" + string
    name += std::to_string(server.number);
    running_server = server.pid;
    // Not SIGINT or SIGTERM: those stop the run with a checkpoint (stop_signals.hpp), after which
    // this object stops the server; and if the run dies, the kernel stops it.
    for (const int signal_number : {SIGHUP, SIGQUIT}) ::signal(signal_number, stop_server_and_reraise);
    setenv("DISPLAY", name.c_str(), 1);
    return std::unique_ptr<HeadlessDisplay>(new HeadlessDisplay("xvfb " + name, server.pid));
#endif
}

HeadlessDisplay::~HeadlessDisplay() {
#ifndef VTK_OPENGL_HAS_OSMESA
    if (server_ > 0) {
        running_server = 0;
        stop_xvfb(server_);
    }
#endif
}

}  // namespace sph::render
