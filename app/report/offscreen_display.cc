#include "offscreen_display.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

namespace robocal::report {
namespace {

constexpr auto kStartTimeout = std::chrono::milliseconds(10000);
constexpr int kReadyFd = 3;  // Xvfb's -displayfd in the child

std::string SocketPath(int number) { return "/tmp/.X11-unix/X" + std::to_string(number); }

// The display number Xvfb writes to `fd` when it is ready ("99\n"), or ""
// when the pipe closes first (the server exited) or `timeout` passes.
std::string ReadDisplayNumber(int fd, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::string text;
  while (text.find('\n') == std::string::npos) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return "";
    pollfd wait_for{fd, POLLIN, 0};
    const int polled = ::poll(&wait_for, 1, static_cast<int>(left.count()));
    if (polled < 0 && errno == EINTR) continue;
    if (polled <= 0) return "";
    char buffer[32];
    const ssize_t got = ::read(fd, buffer, sizeof(buffer));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return "";
    text.append(buffer, static_cast<size_t>(got));
  }
  text.resize(text.find('\n'));
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return "";
  return text;
}

// True when a server accepts connections on the local socket of `number`.
bool SocketAnswers(int number) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string path = SocketPath(number);
  std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
  ::close(fd);
  return ok;
}

// The display number of a local DISPLAY (":N" or ":N.S" or "unix:N"), or -1.
int LocalDisplayNumber(const std::string& display) {
  const size_t colon = display.rfind(':');
  if (colon == std::string::npos) return -1;
  const std::string host = display.substr(0, colon);
  if (!host.empty() && host != "unix" && host != "localhost") return -1;
  const std::string rest = display.substr(colon + 1);
  char* end = nullptr;
  const long number = std::strtol(rest.c_str(), &end, 10);
  if (end == rest.c_str() || number < 0) return -1;
  return static_cast<int>(number);
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ROBOCAL_LEAK_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(ROBOCAL_LEAK_SANITIZER)
// Builds with AddressSanitizer only (docs/testing.md "Sanitizers"). Mesa's
// software driver (swrast_dri.so, which GLX loads for Xvfb) keeps blocks of its
// context in its own globals and is dlclosed by libGLX_mesa before the process
// exits; LeakSanitizer, which checks at exit, then no longer sees the globals
// that point to the blocks and reports them as leaks of an unnamed module.
// Loading the driver once more with RTLD_NODELETE keeps it mapped to the end,
// so LeakSanitizer scans it like any other library: those blocks are reachable,
// and a real leak in robocal's code is still reported. The driver sits in
// dri/ beside libGLX_mesa (Debian: /usr/lib/<multiarch>/dri), or in Mesa's
// override LIBGL_DRIVERS_PATH.
void KeepMesaDriverLoaded() {
  static const bool kept = [] {
    std::string folder;
    if (const char* path = std::getenv("LIBGL_DRIVERS_PATH"); path != nullptr && *path != '\0') {
      folder = std::string(path).substr(0, std::string(path).find(':'));
    } else if (void* glx = ::dlopen("libGLX_mesa.so.0", RTLD_NOW | RTLD_LOCAL)) {
      char origin[4096] = "";
      if (::dlinfo(glx, RTLD_DI_ORIGIN, origin) == 0) folder = std::string(origin) + "/dri";
    }
    return !folder.empty() &&
           ::dlopen((folder + "/swrast_dri.so").c_str(), RTLD_NOW | RTLD_NODELETE) != nullptr;
  }();
  (void)kept;
}
#else
void KeepMesaDriverLoaded() {}
#endif

}  // namespace

OffscreenDisplay::~OffscreenDisplay() { Stop(); }

Status OffscreenDisplay::Acquire() {
  KeepMesaDriverLoaded();  // a no-op unless built with AddressSanitizer
  if (!display_.empty()) return Status::Ok();
  if (const char* current = std::getenv("DISPLAY"); current != nullptr && *current != '\0') {
    had_previous_display_ = true;
    previous_display_ = current;
    const int number = LocalDisplayNumber(current);
    // A remote display is trusted as given; a local one must answer.
    if (number < 0 || SocketAnswers(number)) {
      display_ = current;
      return Status::Ok();
    }
  }
  // Xvfb picks a free display number itself and writes it to the pipe once
  // it accepts connections (-displayfd): no number guessed, no polling, and
  // two reports started at once take two numbers (the server's lock file
  // decides).
  int ready[2];
  if (::pipe2(ready, O_CLOEXEC) != 0) return Status::Error("report: cannot start Xvfb: pipe failed");
  const std::string ready_fd = std::to_string(kReadyFd);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(ready[0]);
    ::close(ready[1]);
    return Status::Error("report: cannot start Xvfb: fork failed");
  }
  if (pid == 0) {
    // The server dies with its parent even if the parent is killed.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    const int null_fd = ::open("/dev/null", O_RDWR);
    if (null_fd >= 0) {
      ::dup2(null_fd, STDIN_FILENO);
      ::dup2(null_fd, STDOUT_FILENO);
      ::dup2(null_fd, STDERR_FILENO);
    }
    if (ready[1] == kReadyFd) {
      ::fcntl(kReadyFd, F_SETFD, 0);  // keep it open across exec
    } else {
      ::dup2(ready[1], kReadyFd);  // dup2 clears close-on-exec on the copy
    }
    // -noreset: without it the server resets whenever its last client
    // disconnects, and a window opened during the reset gets no display
    // (VTK then crashes in XSync) - which happens between two renders.
    ::execlp("Xvfb", "Xvfb", "-displayfd", ready_fd.c_str(), "-screen", "0",
             "1280x1024x24", "-nolisten", "tcp", "-noreset", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(ready[1]);
  const std::string number = ReadDisplayNumber(ready[0], kStartTimeout);
  ::close(ready[0]);
  if (number.empty()) {
    int exit_status = 0;
    const bool exited = ::waitpid(pid, &exit_status, WNOHANG) == pid;
    if (!exited) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      return Status::Error("report: Xvfb did not accept connections within 10 s");
    }
    if (WIFEXITED(exit_status) && WEXITSTATUS(exit_status) == 127) {
      return Status::Error(
          "report: no X display: DISPLAY is not set or not reachable and Xvfb could not be "
          "started (install the Debian package xvfb)");
    }
    return Status::Error("report: Xvfb exited before accepting connections (status " +
                         std::to_string(exit_status) + ")");
  }
  xvfb_pid_ = pid;
  display_ = ":" + number;
  ::setenv("DISPLAY", display_.c_str(), 1);
  return Status::Ok();
}

void OffscreenDisplay::Stop() {
  if (xvfb_pid_ > 0) {
    ::kill(xvfb_pid_, SIGTERM);
    ::waitpid(xvfb_pid_, nullptr, 0);
    xvfb_pid_ = -1;
    if (had_previous_display_) {
      ::setenv("DISPLAY", previous_display_.c_str(), 1);
    } else {
      ::unsetenv("DISPLAY");
    }
  }
  display_.clear();
}

}  // namespace robocal::report
