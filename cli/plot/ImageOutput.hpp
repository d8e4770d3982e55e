#pragma once
// ImageOutput: the `--out` of the commands that draw (plot, compare-experiment, report).
//
// The front end (cli/driver) always writes an HDF5 result file at --out. For these commands
// --out names the image (.png / .pdf) or the HTML page instead, so bind() takes over the
// front end's --out option: the path given is kept here (checked against the allowed
// extensions: CLI11 validation error, exit 2) and the front end's HDF5 file moves beside it
// with the same basename and ".h5" — a record of the configuration (/config) and of the
// numbers drawn. With no --out, the defaults are `<default>.<ext>` and `<default>.h5`.
// (If the front end later gains a way for a command to skip its HDF5 file, only this class
// changes.)
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace granlc::cli::plot {

class ImageOutput {
 public:
  // defaultPath e.g. "granlc-plot.png"; extensions e.g. {".png", ".pdf"} (lower case).
  ImageOutput(std::string defaultPath, std::vector<std::string> extensions);
  void bind(CLI::App& sub);
  const std::string& path() const { return path_; }
  // "fig.png" -> "fig.h5"
  static std::string recordPath(const std::string& image);
  // The CSV beside an image: "fig.png" -> "fig.csv"
  static std::string csvPath(const std::string& image);

 private:
  std::string path_;
  std::vector<std::string> extensions_;
};

}  // namespace granlc::cli::plot
