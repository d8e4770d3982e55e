#pragma once
// The figure scripts scripts/plot/*.py, embedded into the granlc executable at configure time
// (cli/CMakeLists.txt), so that the commands that draw work from build/ without installation.
#include <string_view>
#include <vector>

namespace granlc::cli::plot {

struct EmbeddedScript {
  std::string_view name;    // file name, e.g. "main.py"
  std::string_view source;  // the file's text
};

const std::vector<EmbeddedScript>& embeddedScripts();

}  // namespace granlc::cli::plot
