#pragma once
// ImageOutput: the `--out` of the commands that draw (plot, compare-experiment, report).
//
// These commands write no HDF5 result file (Command::writesResultFile() is false): the front
// end's --out names the image (.png / .pdf) or the HTML page. bind() adds the check of the
// extension to the front end's --out option (CLI11 validation error, exit 2) and keeps the
// path given here; with no --out the default path is used. The numbers drawn are in the CSV
// beside the image (csvPath) and in the JSON summary.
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
  // The CSV beside an image: "fig.png" -> "fig.csv"
  static std::string csvPath(const std::string& image);

 private:
  std::string path_;
  std::vector<std::string> extensions_;
};

}  // namespace granlc::cli::plot
