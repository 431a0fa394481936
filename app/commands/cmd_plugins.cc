// robocal plugins: lists every plugin on the search path with kind, name,
// version and file, and every refused file with the reason (docs/plugins.md).
// Each file is loaded in a child process (`robocal plugins --probe FILE`), so
// a plugin that crashes or hangs in its entry point is reported as refused
// instead of ending the listing.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "robocal/plugin_context.h"
#include "robocal/plugin_registry.h"

extern char** environ;

namespace robocal::cli {
namespace {

constexpr int kProbeTimeout_s = 20;

// What the probes found: the plugins that passed, and (file, reason) of the
// refused files, in search order, a name found twice taken from its first file.
struct Listing {
  std::vector<std::string> search_path;
  std::vector<PluginRecord> plugins;
  std::vector<std::pair<std::string, std::string>> refused;
};

// The child's side: loads `file` and prints the record (or the reason it was
// refused) as one JSON object on stdout.
nlohmann::json ProbeRecord(const std::string& file) {
  const StatusOr<PluginRecord> record = PluginRegistry::LoadFile(file);
  if (!record.ok()) return {{"file", file}, {"refused", record.message()}};
  return {{"file", record->file},
          {"kind", PluginKindName(record->kind)},
          {"name", record->name},
          {"version", record->version},
          {"description", record->description}};
}

std::string SignalName(int signal_number) {
  const char* name = sigabbrev_np(signal_number);
  return name != nullptr ? "SIG" + std::string(name) : "signal " + std::to_string(signal_number);
}

// The parent's side: runs `<this executable> plugins --probe file` and reads
// its answer; a crash, a hang or an unreadable answer is the refusal reason.
nlohmann::json ProbeInChild(const std::string& file) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) return {{"file", file}, {"refused", "cannot probe: pipe"}};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  std::string exe = "/proc/self/exe", command = "plugins", flag = "--probe", path = file;
  char* argv[] = {exe.data(), command.data(), flag.data(), path.data(), nullptr};
  pid_t child = 0;
  const int spawned = posix_spawn(&child, "/proc/self/exe", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (spawned != 0) {
    ::close(pipe_fds[0]);
    return {{"file", file}, {"refused", std::string("cannot probe: ") + std::strerror(spawned)}};
  }
  std::string answer;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kProbeTimeout_s);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd poll_fd{pipe_fds[0], POLLIN, 0};
    if (::poll(&poll_fd, 1, static_cast<int>(left.count())) <= 0) continue;
    char buffer[4096];
    const ssize_t size = ::read(pipe_fds[0], buffer, sizeof(buffer));
    if (size <= 0) break;
    answer.append(buffer, static_cast<size_t>(size));
  }
  ::close(pipe_fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    return {{"file", file},
            {"refused", "did not return from its entry point within " +
                            std::to_string(kProbeTimeout_s) + " s (killed)"}};
  }
  if (WIFSIGNALED(status)) {
    return {{"file", file},
            {"refused", "crashed while loading (" + SignalName(WTERMSIG(status)) +
                            " in the library's constructors or its entry point)"}};
  }
  const nlohmann::json parsed = nlohmann::json::parse(answer, nullptr, false);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !parsed.is_object()) {
    return {{"file", file},
            {"refused", "the probe ended with exit code " +
                            std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                            " without an answer"}};
  }
  return parsed;
}

Listing ProbeAll(const PluginRegistry& registry) {
  Listing listing;
  listing.search_path = registry.SearchPath();
  for (const std::string& file : registry.Files()) {
    const nlohmann::json probe = ProbeInChild(file);
    if (probe.contains("refused")) {
      listing.refused.emplace_back(file, probe.value("refused", std::string()));
      continue;
    }
    PluginRecord record;
    record.file = probe.value("file", file);
    record.kind = probe.value("kind", std::string()) == "target" ? PluginKind::kTarget
                                                                 : PluginKind::kSensor;
    record.name = probe.value("name", std::string());
    record.version = probe.value("version", std::string());
    record.description = probe.value("description", std::string());
    const auto same_name =
        std::find_if(listing.plugins.begin(), listing.plugins.end(),
                     [&](const PluginRecord& r) { return r.name == record.name; });
    if (same_name != listing.plugins.end()) {
      if (same_name->file != record.file) {
        listing.refused.emplace_back(record.file, "plugin '" + record.name +
                                                      "' is already loaded from " +
                                                      same_name->file);
      }
      continue;
    }
    listing.plugins.push_back(std::move(record));
  }
  return listing;
}

nlohmann::json PluginsAsJson(const Listing& registry) {
  nlohmann::json out;
  out["abi_version"] = kPluginAbiVersion;
  out["build_tag"] = HostBuildTag();
  out["search_path"] = registry.search_path;
  out["plugins"] = nlohmann::json::array();
  for (const PluginRecord& record : registry.plugins) {
    out["plugins"].push_back({{"kind", PluginKindName(record.kind)},
                              {"name", record.name},
                              {"version", record.version},
                              {"description", record.description},
                              {"file", record.file}});
  }
  out["refused"] = nlohmann::json::array();
  for (const auto& [file, reason] : registry.refused) {
    out["refused"].push_back({{"file", file}, {"reason", reason}});
  }
  return out;
}

std::string PluginsAsTable(const Listing& registry) {
  std::ostringstream text;
  text << "robocal plugin ABI " << kPluginAbiVersion << ", build tag " << HostBuildTag() << "\n";
  text << "search path:";
  if (registry.search_path.empty()) text << " (no folder found)";
  text << "\n";
  for (const std::string& directory : registry.search_path) text << "  " << directory << "\n";
  text << "\n" << std::left << std::setw(8) << "kind" << std::setw(20) << "name" << std::setw(10)
       << "version" << "file\n";
  for (const PluginRecord& record : registry.plugins) {
    text << std::setw(8) << PluginKindName(record.kind) << std::setw(20) << record.name
         << std::setw(10) << record.version << record.file << "\n";
  }
  if (registry.plugins.empty()) text << "(none)\n";
  if (!registry.refused.empty()) {
    text << "\nrefused:\n";
    for (const auto& [file, reason] : registry.refused) {
      text << "  " << file << "\n    " << reason << "\n";
    }
  }
  return text.str();
}

}  // namespace

void AddPluginsCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "plugins",
      "List the plugins found on the search path (ROBOCAL_PLUGIN_PATH, next to the executable, "
      "the build tree, the install prefix) with kind, name, version and file, and every refused "
      "file with the reason (e.g. an ABI mismatch). Each file is loaded in a child process, so "
      "a plugin that crashes while loading is listed as refused.");
  auto json = std::make_shared<bool>(false);
  auto probe = std::make_shared<std::string>();
  command->add_flag("--json", *json, "Print the list as JSON");
  command->add_option("--probe", *probe,
                      "Load one plugin FILE and print what it is as JSON (what the listing runs "
                      "in a child process per file)")
      ->option_text("FILE");
  command->callback([json, probe] {
    if (!probe->empty()) {
      std::cout << ProbeRecord(*probe).dump() << std::endl;
      return;
    }
    const Listing listing = ProbeAll(GlobalPluginRegistry());
    if (*json) {
      std::cout << PluginsAsJson(listing).dump(2) << "\n";
    } else {
      std::cout << PluginsAsTable(listing);
    }
  });
}

}  // namespace robocal::cli
