// `granlc jeffery`: the noise-free Jeffery reference from an isotropic start
// (solver/reference/JefferyReference.hpp): long-strain (orbit) averages S2, S4, r, η, ω̃ and,
// with --strains, the exact transient from the isotropic state.
//
// Output (granlc-jeffery.h5):
//   /jeffery/{S2, S4, r, eta_deg, omega_tilde, omega_tilde_body, omega_tilde_inplane,
//             period, beta}                                   scalars
//   /jeffery/Q, /jeffery/second_moment, /jeffery/eigenvectors  3×3 (row-major)
//   /jeffery/eigenvalues                                       λ1 ≥ λ2 ≥ λ3
//   /jeffery/inplane/{S2, S4, r, order_2d, omega_tilde}        the in-plane tumbler
//   /jeffery/transient/{strain, S2, S4, eta_deg, r, omega_tilde}  (with --strains)
//   /jeffery/transient/Q                                       n×3×3
//   /distribution/{theta_deg, theta_edges_deg, f_tilde}        f̃(θ) of the long-strain
//                                 density about the flow axis, 90 bins (granlc jsd input)
#include <cstdint>
#include <ostream>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/Command.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Output.hpp"
#include "io/JsonSummary.hpp"
#include "solver/reference/JefferyConfig.hpp"
#include "solver/reference/JefferyReference.hpp"
#include "solver/observe/PolarHistogram.hpp"

namespace granlc::cli {
namespace {

std::vector<double> rowMajor(const Eigen::Matrix3d& m) {
  std::vector<double> v;
  v.reserve(9);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) v.push_back(m(i, j));
  }
  return v;
}

nlohmann::json matrixJson(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    rows.push_back({io::jsonNumber(m(i, 0)), io::jsonNumber(m(i, 1)), io::jsonNumber(m(i, 2))});
  }
  return rows;
}

}  // namespace

class JefferyCommand : public Command {
 public:
  std::string name() const override { return "jeffery"; }
  std::string description() const override {
    return "noise-free Jeffery orbits from an isotropic start: long-strain averages and "
           "transients";
  }
  std::string defaultOutput() const override { return "granlc-jeffery.h5"; }
  void describe(ParameterSet& params) override { cfg_.describe(params); }

  void run(RunContext& ctx) override {
    cfg_.validate();
    const solver::JefferyReference ref(cfg_);
    const solver::JefferyStatistics st = ref.steady();
    const solver::JefferyInPlane ip = ref.inPlane();
    const granlc::stats::NematicOrder& o = st.order;

    io::H5Output& out = ctx.out;
    out.write("jeffery/S2", o.S2);
    out.write("jeffery/S4", st.S4);
    out.write("jeffery/r", o.r);
    out.write("jeffery/eta_deg", o.eta_deg);
    out.write("jeffery/omega_tilde", st.omega_tilde);
    out.write("jeffery/omega_tilde_body", st.omega_tilde_body);
    out.write("jeffery/omega_tilde_inplane", ip.omega_tilde);
    out.write("jeffery/period", ref.period());
    out.write("jeffery/beta", ref.beta());
    out.write("jeffery/Q", rowMajor(o.Q), {3, 3});
    out.write("jeffery/second_moment", rowMajor(st.second_moment), {3, 3});
    out.write("jeffery/eigenvectors", rowMajor(o.eigenvectors), {3, 3});
    out.write("jeffery/eigenvalues", std::vector<double>{o.eigenvalues(0), o.eigenvalues(1),
                                                         o.eigenvalues(2)});
    out.attribute("jeffery", "description",
                  "long-strain (orbit) average of isolated Jeffery spheroids started "
                  "isotropic, no noise, no steric interaction; frame x flow, y gradient, "
                  "z vorticity");
    out.attribute("jeffery", "omega_tilde_definition",
                  "omega_tilde = -2<(u x du/dgamma)_z> (axis rotation, spin excluded); "
                  "omega_tilde_body adds the spin about the axis; omega_tilde_inplane = "
                  "2 alpha/(alpha^2+1), the isolated in-plane tumbler");
    out.attribute("jeffery", "quad_nodes", static_cast<std::int64_t>(ref.quadNodes()));
    out.write("jeffery/inplane/S2", ip.order.S2);
    out.write("jeffery/inplane/S4", ip.S4);
    out.write("jeffery/inplane/r", ip.order.r);
    out.write("jeffery/inplane/order_2d", ip.order_2d);
    out.write("jeffery/inplane/omega_tilde", ip.omega_tilde);

    nlohmann::json& s = ctx.summary;
    s["alpha"] = io::jsonNumber(ref.alpha());
    s["beta"] = io::jsonNumber(ref.beta());
    s["period"] = io::jsonNumber(ref.period());
    s["S2"] = io::jsonNumber(o.S2);
    s["S4"] = io::jsonNumber(st.S4);
    s["r"] = io::jsonNumber(o.r);
    s["eta_deg"] = io::jsonNumber(o.eta_deg);
    s["omega_tilde"] = io::jsonNumber(st.omega_tilde);
    s["omega_tilde_body"] = io::jsonNumber(st.omega_tilde_body);
    s["omega_tilde_inplane"] = io::jsonNumber(ip.omega_tilde);
    s["eigenvalues"] = {io::jsonNumber(o.eigenvalues(0)), io::jsonNumber(o.eigenvalues(1)),
                        io::jsonNumber(o.eigenvalues(2))};
    s["Q"] = matrixJson(o.Q);
    s["inplane"] = {{"S2", io::jsonNumber(ip.order.S2)},
                    {"S4", io::jsonNumber(ip.S4)},
                    {"r", io::jsonNumber(ip.order.r)},
                    {"order_2d", io::jsonNumber(ip.order_2d)},
                    {"omega_tilde", io::jsonNumber(ip.omega_tilde)}};

    const solver::PolarDistribution dist = ref.polarDistribution(90);
    out.write("distribution/theta_deg", dist.centresDeg());
    out.write("distribution/theta_edges_deg", dist.edgesDeg());
    out.write("distribution/f_tilde", dist.f_tilde);
    out.attribute("distribution", "description",
                  "polar-angle pdf f_tilde (per radian) of the long-strain Jeffery density "
                  "about the flow axis; bin averages");

    if (!cfg_.strains.empty()) writeTransient(ref, ctx);

    ctx.log << fmt::format(
        "Jeffery reference, alpha = {:g} (beta = {:.6f}, period = {:.6f} strain units)\n"
        "  long-strain average from isotropic: S2 = {:.6f}  S4 = {:.6f}  r = {:.6f}  "
        "eta = {:.3f} deg\n"
        "  omega_tilde = {:.6f} (axis)  {:.6f} (with spin)  {:.6f} (in-plane tumbler)\n",
        ref.alpha(), ref.beta(), ref.period(), o.S2, st.S4, o.r, o.eta_deg, st.omega_tilde,
        st.omega_tilde_body, ip.omega_tilde);
  }

 private:
  void writeTransient(const solver::JefferyReference& ref, RunContext& ctx) {
    const std::vector<solver::JefferyStatistics> tr = ref.transient(cfg_.strains);
    std::vector<double> strain, s2, s4, eta, r, omega, q;
    for (const auto& t : tr) {
      strain.push_back(t.strain);
      s2.push_back(t.order.S2);
      s4.push_back(t.S4);
      eta.push_back(t.order.eta_deg);
      r.push_back(t.order.r);
      omega.push_back(t.omega_tilde);
      for (const double v : rowMajor(t.order.Q)) q.push_back(v);
    }
    ctx.out.write("jeffery/transient/strain", strain);
    ctx.out.write("jeffery/transient/S2", s2);
    ctx.out.write("jeffery/transient/S4", s4);
    ctx.out.write("jeffery/transient/eta_deg", eta);
    ctx.out.write("jeffery/transient/r", r);
    ctx.out.write("jeffery/transient/omega_tilde", omega);
    ctx.out.write("jeffery/transient/Q", q, {tr.size(), 3, 3});
    ctx.summary["transient_points"] = tr.size();
    ctx.log << fmt::format("  transient from isotropic at {} strains written to "
                           "/jeffery/transient\n", tr.size());
  }

  solver::JefferyConfig cfg_;
};

GRANLC_REGISTER_COMMAND(JefferyCommand);

}  // namespace granlc::cli
