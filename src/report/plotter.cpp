// Runs the embedded plot.py with Debian's python3 + matplotlib (posix_spawn, no shell).

#include "mop/report/plotter.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "mop/core/files.hpp"

extern char** environ;

namespace mop::report {

namespace fs = std::filesystem;

const std::string& plotScript() {
  static const std::string script =
#include "plot_script.inc"
      ;
  return script;
}

namespace {

// The last `n` lines of a text.
std::string tail(const std::string& s, int n) {
  std::size_t pos = s.size();
  for (int k = 0; k <= n && pos > 0; ++k) {
    const std::size_t p = s.rfind('\n', pos - 1);
    if (p == std::string::npos) return s;
    if (k == n) return s.substr(p + 1);
    pos = p;
  }
  return s;
}

}  // namespace

void plotWithMatplotlib(const Json& spec, const std::string& work_dir, const std::string& out_dir,
                        const std::string& python) {
  if (::access(python.c_str(), X_OK) != 0 || fs::is_directory(python))
    throw UnavailableError(
        python +
        ": no such executable; mop report draws its figures with Debian's python3 "
        "and matplotlib (apt-get install python3 python3-matplotlib, as in "
        "scripts/setup.sh)");
  const std::string script = work_dir + "/plot.py", spec_file = work_dir + "/figures.json",
                    log = work_dir + "/plot.log";
  writeTextAtomic(script, plotScript());
  writeJsonFile(spec_file, spec);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> args = {python, script, spec_file, out_dir};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw UnavailableError(python + ": could not be started (" + std::strerror(rc) + ")");
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error(python + ": waitpid failed (" + std::strerror(errno) + ")");
  std::string messages;
  try {
    messages = readTextFile(log);
  } catch (const IoError&) {
  }
  fs::remove(log);
  if (!WIFEXITED(status))
    throw Error(python + " " + script + ": killed by signal " + std::to_string(WTERMSIG(status)));
  const int code = WEXITSTATUS(status);
  if (code == 3)
    throw UnavailableError(python +
                           ": matplotlib is missing (install Debian's python3-matplotlib, "
                           "as scripts/setup.sh does): " +
                           tail(messages, 3));
  if (code != 0)
    throw Error(python + " " + script + " failed (exit " + std::to_string(code) +
                "): " + tail(messages, 12));
  for (const auto& f : spec.at("figures")) {
    const std::string png = out_dir + "/" + f.at("file").get<std::string>();
    if (!fs::is_regular_file(png) || fs::file_size(png) == 0)
      throw IoError(png, "the plotting script did not write this figure");
  }
}

}  // namespace mop::report
