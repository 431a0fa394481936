#include "offscreen_display.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

namespace robocal::report {
namespace {

constexpr int kFirstDisplayNumber = 99;
constexpr int kLastDisplayNumber = 199;
constexpr auto kStartTimeout = std::chrono::seconds(10);

std::string SocketPath(int number) { return "/tmp/.X11-unix/X" + std::to_string(number); }
std::string LockPath(int number) { return "/tmp/.X" + std::to_string(number) + "-lock"; }

bool Exists(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0;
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

// The pid written by the X server into its lock file, or -1.
pid_t LockOwner(int number) {
  std::ifstream lock(LockPath(number));
  long pid = -1;
  if (!(lock >> pid)) return -1;
  return static_cast<pid_t>(pid);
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

}  // namespace

OffscreenDisplay::~OffscreenDisplay() { Stop(); }

Status OffscreenDisplay::Acquire() {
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
  for (int number = kFirstDisplayNumber; number <= kLastDisplayNumber; ++number) {
    if (Exists(SocketPath(number)) || Exists(LockPath(number))) continue;
    const std::string display = ":" + std::to_string(number);
    const pid_t pid = ::fork();
    if (pid < 0) return Status::Error("report: cannot start Xvfb: fork failed");
    if (pid == 0) {
      // The server dies with its parent even if the parent is killed.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      const int null_fd = ::open("/dev/null", O_RDWR);
      if (null_fd >= 0) {
        ::dup2(null_fd, STDIN_FILENO);
        ::dup2(null_fd, STDOUT_FILENO);
        ::dup2(null_fd, STDERR_FILENO);
      }
      // -noreset: without it the server resets whenever its last client
      // disconnects, and a window opened during the reset gets no display
      // (VTK then crashes in XSync) - which happens between two renders.
      ::execlp("Xvfb", "Xvfb", display.c_str(), "-screen", "0", "1280x1024x24", "-nolisten",
               "tcp", "-noreset", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + kStartTimeout;
    bool exited = false;
    int exit_status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid, &exit_status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      // Ours only when the lock file names our child: another robocal may
      // have started a server on the same number at the same moment.
      if (SocketAnswers(number) && LockOwner(number) == pid) {
        xvfb_pid_ = pid;
        display_ = display;
        ::setenv("DISPLAY", display_.c_str(), 1);
        return Status::Ok();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!exited) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      return Status::Error("report: Xvfb " + display + " did not open its socket within 10 s");
    }
    if (WIFEXITED(exit_status) && WEXITSTATUS(exit_status) == 127) {
      return Status::Error(
          "report: no X display: DISPLAY is not set or not reachable and Xvfb could not be "
          "started (install the Debian package xvfb)");
    }
    // Another server took this number meanwhile: try the next one.
  }
  return Status::Error("report: no free X display number in :" +
                       std::to_string(kFirstDisplayNumber) + "..:" +
                       std::to_string(kLastDisplayNumber) + " for Xvfb");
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
