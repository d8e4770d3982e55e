#include "cli/plot/EmbeddedScripts.hpp"

namespace granlc::cli::plot {

const std::vector<EmbeddedScript>& embeddedScripts() {
  static const std::vector<EmbeddedScript> scripts = {
#include "cli/plot/EmbeddedScripts.inc"
  };
  return scripts;
}

}  // namespace granlc::cli::plot
