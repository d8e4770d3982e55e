#pragma once
// PythonRunner: runs the figure scripts (scripts/plot/main.py) on a job description.
//
// The embedded scripts (EmbeddedScripts.hpp) are written to a private temporary directory
// and run as `/usr/bin/python3 main.py job.json` (Debian's python3 with numpy, h5py,
// matplotlib and scipy from apt, scripts/install-deps.sh). Environment overrides, for
// development: GRANLC_PYTHON (the interpreter), GRANLC_PLOT_SCRIPTS (a directory with the
// scripts to use instead of the embedded copies).
//
// The script writes its outputs atomically itself and a result JSON, returned here.
// Exit status 2 of the script (bad input: a missing dataset, a wrong file) becomes a
// granlc::InputError with the script's message; any other failure a std::runtime_error
// (granlc exits 4) with the end of the script's stderr.
#include <string>

#include <nlohmann/json.hpp>

namespace granlc::cli::plot {

class PythonRunner {
 public:
  // `job` must not contain "result" (set here). Blocks until the script ends.
  static nlohmann::json run(nlohmann::json job);
  static std::string interpreter();
};

}  // namespace granlc::cli::plot
