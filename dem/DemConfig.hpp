#pragma once
// DemConfig: every parameter of `granlc dem` (docs/model.md §1, §3; docs/dem.md). One field
// per parameter with its default; keys, units and ranges are listed once, in describe().
// The whole struct is written into every output file (/config) and every checkpoint.
//
// Protocol (defaults from the paper): N = 2000 polydisperse spheres (δ = 0.2), random
// insertion at φ = 0.4 with the overlaps pushed apart (or sequential insertion without
// overlap), isotropic compression to the mean stress P (mode stress) or to the packing
// fraction phi (mode volume), then shear at γ̇ = I/(d √(ρ/P)) to strain-end, statistics
// (1000 snapshots) from strain-stats. Constant normal stress: L_y follows the P_yy
// controller of dem/integrate/StressBarostat.hpp; constant volume: the box stays fixed.
#include <string>

#include "dem/forces/CapsulePairList.hpp"
#include "dem/measure/DemMeasurement.hpp"

namespace granlc {
class ParameterSet;
}

namespace granlc::dem {

struct DemConfig {
  // Grains.
  std::string shape = "sphere";        // sphere | spheroid | superellipsoid | rod (= superellipsoid)
  double alpha = 3.0;                  // aspect ratio c/a of spheroids and rods, [1, 10]
  double n1 = 5.0, n2 = 2.0;           // superellipsoid exponents (rods: 5, 2), [2, 100]
  std::string radius_model = "curvature";  // R*: curvature (Gaussian, capped) | mean-curvature | volume-equivalent
  double radius_cap = 1.0;             // local radius ≤ cap × max(a, c), or R* ≤ cap × R*_v (radius_cap_basis)
  std::string radius_cap_basis = "long-semi-axis";  // long-semi-axis | pair-volume-equivalent (LIGGGHTS)
  double newton_tolerance = 1e-7;      // ShapeContactOptions::tolerance
  int newton_max_iterations = 40;      // ShapeContactOptions::maxIterations
  int grains = 2000;                   // N >= 2
  double polydispersity = -1.0;        // δ: diameters uniform in [1 − δ, 1 + δ] × nominal;
                                       // −1: automatic (0.2; 0 for superellipsoids/rods)
  std::string read_data;               // start from a LAMMPS data file (atom style sphere)
  // Box and loading.
  std::string mode = "stress";         // stress (constant P_yy) | volume (constant φ)
  double pressure = 1.0;               // imposed normal stress P (= 1 defines the units)
  double phi = 0.6;                    // mode volume: packing fraction
  double inertial_number = 0.1;        // I = γ̇ d √(ρ/P)
  double shear_rate = 0.0;             // γ̇ directly (0: from the inertial number)
  std::string diameter_convention = "volume";  // volume (d = 1) | authors (d = 2(2a + c)/3)
  // Insertion and compression.
  std::string insertion = "random";    // random (overlaps pushed apart) | sequential | overlapping (kept)
  double phi_insert = 0.4;
  int relax_steps = 0;                 // DEM steps without deformation after the insertion (authors: 3000)
  std::string compression = "isotropic";  // isotropic | none (shear at once, the P_yy barostat compacts)
  std::string barostat_remap = "affine";  // affine | none (L_y changes, the grains follow by contact)
  double compress_rate = 0.02;         // mode volume: compression strain rate [1/time]
  double compress_tol = 0.02;          // mode stress: |P/P0 − 1| ending the compression
  double compress_time_max = 500.0;    // longest compression [time]
  double barostat_gain = 0.02;         // (1/L) dL/dt = gain (P − P0)/P0 … [1/time]
  double barostat_max_rate = 0.05;     // … clamped to ± this [1/time]
  // Shear and statistics.
  double strain_end = 30.0;
  double strain_stats = 20.0;
  int snapshots = 1000;
  double sample_strain = 0.01;         // time-series interval (strain); also sets the step
                                       // interval of the compression samples
  int shear_steps = 0;                 // > 0: shear exactly this many steps (benchmarks)
  // Contacts (docs/model.md §3).
  double mu = 0.5;                     // μp
  double restitution = 0.1;            // e
  double poisson = 0.3;
  double kappa = 2150.0;               // E = κ^{3/2} P
  bool force_kappa = false;
  std::string tensile = "keep";        // keep | clamp
  std::string coulomb_normal = "positive";  // F_c of the Coulomb limit: positive (max(F_n, 0)) | absolute (|F_n|, LIGGGHTS)
  // Integration.
  double dt_fraction = 0.12;           // of min(Rayleigh, Hertz) time of the smallest grain
  double dt = 0.0;                     // 0: automatic
  double skin = 0.3;                   // neighbour-list skin [d]
  double candidate_margin = CapsulePairList::kDefaultMargin;  // shaped grains [d] (speed only)
  bool momentum_removal = true;
  int seed = 1;
  int threads = 1;                     // OpenMP threads of the force loop
  // Output, checkpoints.
  std::string dump;                    // LAMMPS-style dump file (empty: none)
  int dump_every = 1000;               // steps between dump frames (0: one at every snapshot)
  std::string checkpoint;              // checkpoint file (empty: <out>.checkpoint.h5)
  double checkpoint_interval = 600.0;  // wall seconds between periodic checkpoints (0: none)
  std::string resume;                  // continue from this checkpoint
  int stop_after_steps = 0;            // > 0: checkpoint and stop after this many steps
  double max_grain_steps = 2e11;       // cost limit, grains x steps (docs/contract.md)

  static constexpr int kMaxGrains = 1000000;
  static constexpr double kMaxSamples = 1e6;          // time-series rows
  static constexpr double kMaxSnapshotValues = 2e8;   // snapshots x grains
                                       // of this invocation (batch slots, tests)
  // The steady-state measurement at the end (dem/measure/DemMeasurement.hpp; its window range is
  // [strain-stats, strain-end) unless window = detect).
  MeasurementConfig measurement;

  void describe(ParameterSet& ps);
  void validate() const;

  // Keys that may differ between a checkpoint and the run that resumes it (run control and
  // the measurement options, which do not change the trajectory).
  static bool isRunControlKey(const std::string& key);
  // The run-control keys that change neither the trajectory nor the measurement (resume,
  // checkpoint, checkpoint-interval, stop-after-steps, max-grain-steps, threads, dump, dump-every,
  // candidate-margin): a finished run is the same run whatever they were.
  static bool isSessionKey(const std::string& key);
  double youngsModulus() const;
  bool shaped() const { return shape != "sphere"; }
  double effectivePolydispersity() const;
  // The grain shape of the run (volume-equivalent diameter 1; spheres: radius 1/2).
  double shapeN1() const;
  double shapeN2() const;
};

}  // namespace granlc::dem
