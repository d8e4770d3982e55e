#include "cli/plot/PythonRunner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "cli/plot/EmbeddedScripts.hpp"
#include "core/Error.hpp"

extern char** environ;

namespace granlc::cli::plot {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A temporary directory removed on scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "granlc-plot-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("cannot create a temporary directory");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

std::string lastLines(const std::string& s, std::size_t n) {
  std::size_t pos = s.size();
  for (std::size_t k = 0; k <= n && pos != std::string::npos && pos > 0; ++k) pos = s.rfind('\n', pos - 1);
  return pos == std::string::npos ? s : s.substr(pos + 1);
}

}  // namespace

std::string PythonRunner::interpreter() {
  const char* env = std::getenv("GRANLC_PYTHON");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string("/usr/bin/python3");
}

nlohmann::json PythonRunner::run(nlohmann::json job) {
  const std::string python = interpreter();
  if (::access(python.c_str(), X_OK) != 0)
    throw InputError("drawing needs " + python +
                     " with numpy, h5py, matplotlib and scipy (Debian packages, scripts/install-deps.sh)");
  TempDir tmp;
  fs::path scripts = tmp.path;
  if (const char* dev = std::getenv("GRANLC_PLOT_SCRIPTS"); dev != nullptr && *dev != '\0') {
    scripts = dev;
  } else {
    for (const EmbeddedScript& s : embeddedScripts()) {
      std::ofstream f(tmp.path / std::string(s.name));
      f << s.source;
      if (!f) throw std::runtime_error("cannot write the figure scripts to " + tmp.path.string());
    }
  }
  const fs::path jobFile = tmp.path / "job.json";
  const fs::path resultFile = tmp.path / "result.json";
  const fs::path errFile = tmp.path / "stderr.txt";
  job["result"] = resultFile.string();
  {
    std::ofstream f(jobFile);
    f << job.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (!f) throw std::runtime_error("cannot write " + jobFile.string());
  }
  const std::string mainPy = (scripts / "main.py").string();
  const std::string jobPath = jobFile.string();
  const std::string errPath = errFile.string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<std::string> args{python, "-B", mainPy, jobPath};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + python);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waitpid failed for " + python);
  }
  const std::string err = slurp(errFile);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 2) {
    std::string msg = err;
    if (const auto p = msg.rfind("error: "); p != std::string::npos) msg = msg.substr(p + 7);
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    throw InputError(msg);
  }
  if (code != 0)
    throw std::runtime_error("the figure script failed (status " + std::to_string(code) + "): " + lastLines(err, 6));
  try {
    return nlohmann::json::parse(slurp(resultFile));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("the figure script wrote no valid result: ") + e.what());
  }
}

}  // namespace granlc::cli::plot
