#include "cli/plot/ImageOutput.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <CLI/CLI.hpp>

namespace granlc::cli::plot {

namespace {

std::string lowerExtension(const std::string& p) {
  std::string e = std::filesystem::path(p).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

std::string withExtension(const std::string& p, const std::string& ext) {
  return std::filesystem::path(p).replace_extension(ext).string();
}

}  // namespace

ImageOutput::ImageOutput(std::string defaultPath, std::vector<std::string> extensions)
    : path_(std::move(defaultPath)), extensions_(std::move(extensions)) {}

std::string ImageOutput::csvPath(const std::string& image) { return withExtension(image, ".csv"); }

void ImageOutput::bind(CLI::App& sub) {
  CLI::Option* out = sub.get_option_no_throw("--out");
  if (out == nullptr) return;
  std::string allowed;
  for (const auto& e : extensions_) allowed += (allowed.empty() ? "" : " or ") + e;
  out->description("output file (" + allowed + ", default " + path_ +
                   "); the data drawn go to the same name with .csv");
  out->check(CLI::Validator(
      [this, allowed](std::string& value) -> std::string {
        const std::string ext = lowerExtension(value);
        if (std::find(extensions_.begin(), extensions_.end(), ext) == extensions_.end())
          return "must be a " + allowed + " file, got '" + value + "'";
        path_ = value;
        return std::string();
      },
      "FILE"));
}

}  // namespace granlc::cli::plot
