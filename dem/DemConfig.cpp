#include "dem/DemConfig.hpp"

#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"

namespace granlc::dem {

// One table of every parameter, kept whole: its order is the order of --help and of the
// TOML written into every output.
void DemConfig::describe(ParameterSet& ps) {
  ps.add("shape", shape,
         "grain shape: sphere, spheroid (prolate, aspect alpha), superellipsoid (exponents n1, n2) or rod "
         "(= superellipsoid, default n1 = 5, n2 = 2)",
         {"sphere", "spheroid", "superellipsoid", "rod"});
  ps.add("alpha", alpha, "1", "aspect ratio c/a of spheroids and superellipsoids", Range::closed(1.0, 10.0));
  ps.add("n1", n1, "1", "superellipsoid exponent along the axis (profile; rods 5)", Range::closed(2.0, 100.0));
  ps.add("n2", n2, "1", "superellipsoid exponent of the cross-section (2: circular)", Range::closed(2.0, 100.0));
  ps.add("radius-model", radius_model,
         "R* of non-spherical contacts: curvature (Gaussian curvature, capped; the authors' choice), "
         "mean-curvature, or volume-equivalent (constant per pair; the force is still a gradient only to first order in the overlap, docs/dem-shapes.md)",
         {"curvature", "mean-curvature", "volume-equivalent"});
  ps.add("radius-cap", radius_cap, "1",
         "cap of the curvature radius: each grain's local radius <= radius-cap x its long semi-axis, or (radius-cap-basis "
         "pair-volume-equivalent) R* <= radius-cap x the pair's volume-equivalent R*",
         Range::positive());
  ps.add("radius-cap-basis", radius_cap_basis,
         "what radius-cap multiplies: long-semi-axis (granlc) or pair-volume-equivalent (LIGGGHTS's curvatureLimitFactor, "
         "the authors' 100; docs/dem-shapes.md)",
         {"long-semi-axis", "pair-volume-equivalent"});
  ps.add("newton-tolerance", newton_tolerance, "1", "contact-detection Newton tolerance (lateral offset of the support points / min semi-axis; midway start: scaled residual)",
         Range::open(0.0, 1e-3));
  ps.add("newton-max-iterations", newton_max_iterations, "1", "contact-detection Newton iterations per stage (midway start, common normal) before a failure",
         Range::closed(5, 1000));
  ps.add("grains", grains, "1", "number of grains N", Range::closed(2, kMaxGrains));
  ps.add("polydispersity", polydispersity, "1",
         "volume-equivalent diameters uniform in [1-d, 1+d] x nominal (number-mean 1); -1: automatic (0.2, "
         "superellipsoids/rods 0)",
         Range{-1.0, 1.0, false, true});
  ps.add("read-data", read_data, "start from this LAMMPS data file (atom style sphere) instead of inserting grains");
  ps.add("mode", mode, "stress: constant normal stress P_yy = pressure; volume: constant packing fraction phi",
         {"stress", "volume"});
  ps.add("pressure", pressure, "P", "imposed normal stress (1 defines the unit)", Range::closed(1e-12, 1e12));
  ps.add("phi", phi, "1", "mode volume: packing fraction", Range::open(0.0, 1.0));
  ps.add("inertial-number", inertial_number, "1", "inertial number I = gamma-dot d sqrt(rho/P)",
         Range{0.0, 1.0, true, false});
  ps.add("shear-rate", shear_rate, "1/time",
         "shear rate (0: from inertial-number; its inertial number must be <= 1)", Range::nonnegative());
  ps.add("diameter-convention", diameter_convention,
         "d of the inertial number: volume (volume-equivalent, d = 1) or authors (d = 2(2a+c)/3)",
         {"volume", "authors"});
  ps.add("insertion", insertion,
         "random (overlaps allowed, pushed apart; shapes at a bounding-sphere phi-insert), sequential (no overlap; "
         "stalls near phi 0.3-0.38) or overlapping (random positions and orientations at the true phi-insert, overlaps "
         "kept for relax-steps to relax: the authors' insertion)",
         {"random", "sequential", "overlapping"});
  ps.add("phi-insert", phi_insert, "1", "packing fraction of the insertion", Range{0.0, 0.58, true, false});
  ps.add("relax-steps", relax_steps, "1",
         "DEM steps without deformation after the insertion, before the compression (the authors: 3000)",
         Range::closed(0, 100000000));
  ps.add("compression", compression,
         "isotropic (the box is compressed to the pressure, or to phi, before the shear) or none (mode stress: the "
         "shear starts after the relaxation and the P_yy barostat compacts the packing while it shears, the authors' "
         "protocol)",
         {"isotropic", "none"});
  ps.add("compress-rate", compress_rate, "1/time", "mode volume: compression strain rate", Range::positive());
  ps.add("compress-tol", compress_tol, "1", "mode stress: compression ends at |P/pressure - 1| below this",
         Range::open(0.0, 1.0));
  ps.add("compress-time-max", compress_time_max, "time", "longest compression", Range::positive());
  ps.add("barostat-gain", barostat_gain, "1/time", "(1/L) dL/dt = gain (P - pressure)/pressure",
         Range{0.0, 1e6, true, false});
  ps.add("barostat-max-rate", barostat_max_rate, "1/time", "limit of |(1/L) dL/dt|", Range{0.0, 10.0, true, false});
  ps.add("barostat-remap", barostat_remap,
         "how the shear-stage barostat changes L_y: affine (every grain's y scaled with L_y) or none (L_y alone changes, "
         "the grains follow by contact: LIGGGHTS's fix deform without remapping positions)",
         {"affine", "none"});
  ps.add("strain-end", strain_end, "strain", "total shear strain", Range::positive());
  ps.add("strain-stats", strain_stats, "strain", "statistics (snapshots) from this strain on", Range::nonnegative());
  ps.add("snapshots", snapshots, "1", "snapshots in [strain-stats, strain-end)", Range::atLeast(0));
  ps.add("sample-strain", sample_strain, "strain", "time-series sampling interval", Range::positive());
  ps.add("shear-steps", shear_steps, "1", "> 0: shear exactly this many steps instead of to strain-end",
         Range::atLeast(0));
  ps.add("mu", mu, "1", "interparticle friction coefficient mu_p", Range::closed(0.0, 100.0));
  ps.add("restitution", restitution, "1", "normal coefficient of restitution e", Range{0.0, 1.0, true, false});
  ps.add("poisson", poisson, "1", "Poisson ratio", Range::open(-1.0, 0.5));
  ps.add("kappa", kappa, "1", "contact-stiffness number kappa = (E/P)^(2/3) (>= 2000 unless force-kappa)",
         Range{0.0, 1e12, true, false});
  ps.add("force-kappa", force_kappa, "accept kappa < 2000");
  ps.add("tensile", tensile, "normal force: keep (tensile part kept, as LAMMPS) or clamp (>= 0); e is returned either way",
         {"keep", "clamp"});
  ps.add("coulomb-normal", coulomb_normal,
         "normal force of the Coulomb limit |F_t| <= mu F_c: positive (F_c = max(F_n, 0), no friction while the damped "
         "force is tensile) or absolute (F_c = |F_n|, LIGGGHTS's tangential history model)",
         {"positive", "absolute"});
  ps.add("dt-fraction", dt_fraction, "1", "time step as a fraction of min(Rayleigh, Hertz) time of the smallest grain",
         Range{0.0, 0.5, true, false});
  ps.add("dt", dt, "time", "time step (0: automatic from dt-fraction)", Range::nonnegative());
  ps.add("skin", skin, "d", "neighbour-list skin", Range{0.0, 5.0, true, false});
  ps.add("candidate-margin", candidate_margin, "d",
         "spheroids/rods: margin of the capsule candidate list (dem/forces/CapsulePairList.hpp); changes the speed only, "
         "never the trajectory",
         Range{0.0, 5.0, true, false});
  ps.add("momentum-removal", momentum_removal, "remove the mean peculiar velocity every step");
  ps.add("seed", seed, "1", "random seed (insertion, orientations)", Range::atLeast(0));
  ps.add("threads", threads, "1", "OpenMP threads of the force loop", Range::closed(1, 256));
  ps.add("dump", dump, "LAMMPS-style dump file for OVITO (empty: none)");
  ps.add("dump-every", dump_every, "1", "steps between dump frames (0: a frame at every snapshot)", Range::atLeast(0));
  ps.add("checkpoint", checkpoint, "checkpoint file (empty: <out>.checkpoint.h5)");
  ps.add("checkpoint-interval", checkpoint_interval, "s", "wall time between periodic checkpoints (0: none)",
         Range::nonnegative());
  ps.add("resume", resume, "continue the run stored in this checkpoint (same configuration)");
  ps.add("stop-after-steps", stop_after_steps, "1",
         "> 0: write the checkpoint and stop after this many steps of this invocation", Range::atLeast(0));
  ps.add("max-grain-steps", max_grain_steps, "1",
         "cost limit in grains x time steps (one grain-step costs about 0.2-1.3 us on one core): a run whose shear "
         "alone needs more is refused before it starts, and a run whose steps (compression included) reach it stops "
         "with exit 3 (checkpoint kept; resume with a larger value)",
         Range::closed(1.0, 1e18));
  measurement.describe(ps, false);
}

double DemConfig::effectivePolydispersity() const {
  if (polydispersity >= 0.0) return polydispersity;
  return (shape == "superellipsoid" || shape == "rod") ? 0.0 : 0.2;
}

double DemConfig::shapeN1() const { return (shape == "superellipsoid" || shape == "rod") ? n1 : 2.0; }
double DemConfig::shapeN2() const { return (shape == "superellipsoid" || shape == "rod") ? n2 : 2.0; }

double DemConfig::youngsModulus() const { return std::pow(kappa, 1.5) * pressure; }

void DemConfig::validate() const {
  if (kappa < 2000.0 && !force_kappa)
    throw ParameterError("kappa", ">= 2000 (docs/model.md §1; pass force-kappa to accept less)", fmt::format("{}", kappa));
  if (strain_stats >= strain_end && snapshots > 0 && shear_steps == 0)
    throw ParameterError("strain-stats", fmt::format("< strain-end = {}", strain_end), fmt::format("{}", strain_stats));
  measurement.validate();
  if (polydispersity < 0.0 && polydispersity != -1.0)
    throw ParameterError("polydispersity", "-1 (automatic) or in [0, 1)", fmt::format("{}", polydispersity));
  if (!read_data.empty() && shape != "sphere")
    throw ParameterError("shape", "sphere with read-data", shape);
  if (compression == "none" && mode != "stress")
    throw ParameterError("compression", "isotropic in mode volume (none needs the P_yy barostat of mode stress)",
                         compression);
  // The curvature options of non-spherical contacts mean nothing for spheres (R* is
  // r_i r_j/(r_i + r_j)): refused rather than silently ignored.
  const char* sphereOnly = "its default for shape sphere (it applies to spheroids, superellipsoids and rods)";
  if (shape == "sphere" && radius_model != "curvature") throw ParameterError("radius-model", sphereOnly, radius_model);
  if (shape == "sphere" && radius_cap_basis != "long-semi-axis")
    throw ParameterError("radius-cap-basis", sphereOnly, radius_cap_basis);
  if (shape == "sphere" && radius_cap != 1.0) throw ParameterError("radius-cap", sphereOnly, fmt::format("{}", radius_cap));
  // What the stored series may cost in memory (docs/contract.md): at most kMaxSamples
  // time-series rows and kMaxSnapshotValues grain-frames of snapshots.
  if (sample_strain > strain_end)
    throw ParameterError("sample-strain", fmt::format("<= strain-end = {}", strain_end), fmt::format("{}", sample_strain));
  if (strain_end / sample_strain > kMaxSamples)
    throw ParameterError("sample-strain",
                         fmt::format(">= strain-end / {:g} = {:.3g} (at most {:g} time-series rows)", kMaxSamples,
                                     strain_end / kMaxSamples, kMaxSamples),
                         fmt::format("{}", sample_strain));
  if (static_cast<double>(snapshots) * grains > kMaxSnapshotValues)
    throw ParameterError("snapshots",
                         fmt::format("<= {:.0f} for {} grains (at most {:g} grain-frames of snapshots)",
                                     std::floor(kMaxSnapshotValues / grains), grains, kMaxSnapshotValues),
                         std::to_string(snapshots));
}

bool DemConfig::isSessionKey(const std::string& key) {
  static const std::set<std::string> keys = {"resume", "checkpoint", "checkpoint-interval", "stop-after-steps", "max-grain-steps",
                                             "threads", "dump", "dump-every", "candidate-margin"};
  return keys.count(key) != 0;
}

bool DemConfig::isRunControlKey(const std::string& key) {
  if (isSessionKey(key)) return true;
  static const std::set<std::string> analysis = [] {
    MeasurementConfig m;
    ParameterSet ps("dem");
    m.describe(ps, false);
    std::set<std::string> k;
    for (const Parameter& p : ps.all()) k.insert(p.key);
    return k;
  }();
  return analysis.count(key) != 0;
}

}  // namespace granlc::dem
