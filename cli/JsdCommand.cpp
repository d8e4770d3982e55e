// `granlc jsd A B`: √JSD between two polar-angle distributions f̃(θ)
// (solver/observe/JensenShannon.hpp). Each input is either a granlc HDF5 result holding
// /distribution/theta_deg (bin centres, degrees) and /distribution/f_tilde (and, when
// present, /distribution/theta_edges_deg), or a two-column CSV file (angle in degrees,
// density; solver/observe/PolarCsvReader.hpp). HDF5 is recognised by its file signature.
//
// Output (granlc-jsd.h5):
//   /jsd/sqrt_jsd, /jsd/jsd          scalars
//   /jsd/rebinned                    1 if the inputs were put on a common grid first
//   /jsd/theta_edges_deg             the grid compared
//   /jsd/f_tilde_a, /jsd/f_tilde_b   the two inputs on that grid, normalised
#include <CLI/CLI.hpp>

#include <array>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/Command.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"
#include "io/JsonSummary.hpp"
#include "solver/observe/JensenShannon.hpp"
#include "solver/observe/PolarCsvReader.hpp"
#include "solver/observe/PolarHistogram.hpp"

namespace granlc::cli {
namespace {

bool looksLikeHdf5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open file", path));
  std::array<char, 8> sig{};
  in.read(sig.data(), static_cast<std::streamsize>(sig.size()));
  static constexpr std::array<unsigned char, 8> kHdf5{0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() != static_cast<std::streamsize>(sig.size())) return false;
  for (std::size_t i = 0; i < sig.size(); ++i) {
    if (static_cast<unsigned char>(sig[i]) != kHdf5[i]) return false;
  }
  return true;
}

solver::PolarDistribution readHdf5Distribution(const std::string& path) {
  const io::H5Input in(path);
  for (const char* name : {"/distribution/theta_deg", "/distribution/f_tilde"}) {
    if (!in.isDataset(name)) {
      throw InputError(fmt::format("{}: no dataset '{}' (a granlc result with a polar "
                                   "distribution is needed)", path, name));
    }
  }
  const std::vector<double> theta = in.readDoubles("/distribution/theta_deg");
  const std::vector<double> f = in.readDoubles("/distribution/f_tilde");
  if (theta.size() != f.size()) {
    throw InputError(fmt::format("{}: /distribution/theta_deg has {} values but "
                                 "/distribution/f_tilde has {}", path, theta.size(), f.size()));
  }
  if (in.isDataset("/distribution/theta_edges_deg")) {
    const std::vector<double> edgesDeg = in.readDoubles("/distribution/theta_edges_deg");
    solver::PolarDistribution d;
    for (const double e : edgesDeg) d.edges.push_back(e * std::numbers::pi / 180.0);
    d.f_tilde = f;
    d.validate(path);
    return d;
  }
  return solver::polarFromCentresDeg(theta, f, path);
}

solver::PolarDistribution readDistribution(const std::string& path) {
  return looksLikeHdf5(path) ? readHdf5Distribution(path) : solver::readPolarCsv(path);
}

}  // namespace

class JsdCommand : public Command {
 public:
  std::string name() const override { return "jsd"; }
  std::string description() const override {
    return "square root of the Jensen-Shannon divergence between two polar distributions";
  }
  std::string defaultOutput() const override { return "granlc-jsd.h5"; }
  void describe(ParameterSet& params) override {
    params.add("common-bins", commonBins_, "1",
               "bins of the common uniform grid on [0, 90] deg used when the two inputs "
               "have different grids (0 = the smaller bin count)",
               Range::closed(0.0, 100000.0));
  }
  std::vector<std::string> inputs() const override { return files_; }
  void positionals(CLI::App& sub) override {
    sub.add_option("inputs", files_,
                   "two polar distributions: granlc HDF5 results (/distribution/theta_deg, "
                   "/distribution/f_tilde) or CSV files (angle in degrees, density)")
        ->expected(2)
        ->required();
  }

  void run(RunContext& ctx) override {
    if (files_.size() != 2) {
      throw InputError(fmt::format("jsd needs exactly two input files, got {}", files_.size()));
    }
    const solver::PolarDistribution a = readDistribution(files_[0]);
    const solver::PolarDistribution b = readDistribution(files_[1]);
    const solver::JsdComparison c =
        solver::compareDistributions(a, b, commonBins_, files_[0], files_[1]);

    ctx.out.write("jsd/sqrt_jsd", c.sqrt_jsd);
    ctx.out.write("jsd/jsd", c.jsd);
    ctx.out.write("jsd/rebinned", static_cast<std::int64_t>(c.rebinned ? 1 : 0));
    ctx.out.write("jsd/theta_edges_deg", c.a.edgesDeg());
    ctx.out.write("jsd/f_tilde_a", c.a.f_tilde);
    ctx.out.write("jsd/f_tilde_b", c.b.f_tilde);
    ctx.out.attribute("jsd", "input_a", files_[0]);
    ctx.out.attribute("jsd", "input_b", files_[1]);
    ctx.out.attribute("jsd", "definition",
                      "JSD = (KL(a||m) + KL(b||m))/2, m = (a+b)/2, base-2 logarithms, on bin "
                      "masses of f_tilde; sqrt_jsd in [0, 1]");

    ctx.summary["sqrt_jsd"] = io::jsonNumber(c.sqrt_jsd);
    ctx.summary["jsd"] = io::jsonNumber(c.jsd);
    ctx.summary["inputs"] = files_;
    ctx.summary["bins"] = c.a.bins();
    ctx.summary["rebinned"] = c.rebinned;

    if (c.rebinned) {
      ctx.log << fmt::format("inputs have different grids ({} and {} bins): both re-binned onto "
                             "{} uniform bins on [0, 90] deg\n", a.bins(), b.bins(), c.a.bins());
    }
    ctx.log << fmt::format("sqrt(JSD) = {:.6f}   (JSD = {:.6g} bits, {} bins)\n", c.sqrt_jsd,
                           c.jsd, c.a.bins());
  }

 private:
  std::vector<std::string> files_;
  int commonBins_ = 0;
};

GRANLC_REGISTER_COMMAND(JsdCommand);

}  // namespace granlc::cli
