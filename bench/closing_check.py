#!/usr/bin/python3
"""Closing check of the DEM -> calibration -> continuum chain (docs/calibration.md).

Usage: bench/closing_check.py [CALIBRATION.h5] [--samples K] [--seed S] [--granlc PATH]
       (default data/calibration-spheroids.h5)

Reads a file written by `granlc calibrate` (with --compare-model true, the default): for
every run it holds the DEM observables and the steady state of the calibrated continuum
model at the run's (alpha, mu_p, phi) (calibration/Calibrator.cpp: model_S2,
model_eta_deg, ...). Prints one row per calibration point:

  alpha, mu_p, S2 (DEM +- err), S2 (model), dS2, eta (DEM), eta (model), d eta, r,
  omega~ (DEM), omega~ (model), sqrt JSD (DEM vs model), verdict

Screening regime (alpha >= 3 and mu_p <= 0.1): the model must be steady (model_status) and
match within |dS2| <= 0.03 and |d eta| <= 3 deg (PASS / FAIL); a tumbling or wagging model's
S2 and eta are a snapshot, shown with its status. Elsewhere the same figures are reported (INFO). Then
the two-state sharpness k per alpha and the tube-model exponents -nu with their 95 % intervals.
Exit status 1 if a screening point fails or there is no screening point, 2 on bad input.

--samples K (robustness of the screening-regime verdicts to the calibration's own
uncertainty): for every screening point, K draws of the six drive coefficients
(c0, c2, s2 at low and high friction) from the normal distribution of their fit
(/calibration/closures/drive_covariance: that of the fit that gave the drive states,
calibrate --drive-states; docs/calibration.md step 3b), every other
closure as tabulated; each draw is solved as the table's model is (`granlc solve`, the run's
phi, the DEM's director as the start, tail-tol 1e-6, l-max 128) and judged by the same
bounds. Prints per point the fraction of draws that pass, that are not steady, and the
spread of dS2 and d eta. Informational: the exit status is that of the table itself.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import h5py
    import numpy as np
except ImportError as e:  # scripts/install-deps.sh installs python3-h5py and python3-numpy
    sys.exit(f"closing_check: {e}; run scripts/install-deps.sh (Debian python3-h5py, python3-numpy)")

DS2_MAX = 0.03
DETA_MAX = 3.0


def value(g, name):
    return float(g[name][()]) if name in g else float("nan")


def tabulated(cal, alpha):
    """Per-alpha closures of the table at a tabulated alpha (index, dict) or None."""
    alphas = cal["alpha"][()]
    hits = [i for i, a in enumerate(alphas) if abs(a - alpha) <= 1e-9 * max(1.0, abs(a))]
    if not hits:
        return None
    i = hits[0]
    c = {k: float(cal[f"closures/{k}"][()][i]) for k in
         ("c0_low", "c2_low", "s2_low", "c0_high", "c2_high", "s2_high", "cd_low", "cd_high", "nu_low", "nu_high")}
    c["mu_t"] = float(cal["two_state/mu_t"][()][i])
    c["k"] = float(cal["two_state/k"][()][i])
    return i, c


def solve_model(granlc, g, clos, shape, scratch):
    """The calibrated model at run g's (alpha, mu_p, phi) with closures clos, as the table's own."""
    a, mu, phi, eta = value(g, "alpha"), value(g, "mu"), value(g, "phi"), value(g, "eta_deg")
    args = [granlc, "solve", "--shape", shape, "--alpha", repr(a), "--mu", repr(mu), "--phi", repr(phi),
            "--drive", "empirical", "--diffusivity", "tube", "--friction-switch", "true",
            "--mu-t", repr(clos["mu_t"]), "--k", repr(clos["k"]),
            "--initial-angle", repr(max(-89.0, min(89.0, eta))), "--tail-tol", "1e-6", "--l-max", "128",
            "--out", scratch, "--json", "--quiet"]
    for k in ("c0_low", "c2_low", "s2_low", "c0_high", "c2_high", "s2_high", "cd_low", "cd_high", "nu_low", "nu_high"):
        args += ["--" + k.replace("_", "-"), repr(clos[k])]
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        return {"status": f"error {p.returncode}: {p.stderr.strip()[-200:]}"}
    return json.loads(p.stdout)


def robustness(cal, rows, samples, seed, granlc):
    shape = cal.attrs.get("shape", "spheroid")
    shape = shape.decode() if isinstance(shape, bytes) else str(shape)
    if "closures/drive_covariance" not in cal:
        print("robustness: this table has no /calibration/closures/drive_covariance (calibrate again)")
        return
    cov_all = cal["closures/drive_covariance"][()]
    rng = np.random.default_rng(seed)
    scratch = os.path.join(tempfile.mkdtemp(prefix="granlc-closing-"), "model.h5")
    names = ("c0_low", "c2_low", "s2_low", "c0_high", "c2_high", "s2_high")
    print(f"robustness of the screening verdicts: {samples} draws per point of (c0, c2, s2)_low,high from the "
          f"drive states' joint covariance (closures/drive_covariance) (seed {seed})")
    print(f"{'alpha':>5} {'mu_p':>7} {'pass':>6} {'unsteady':>8} {'dS2 median [5%, 95%]':>28} "
          f"{'d eta median [5%, 95%]':>28}")
    for g in rows:
        a, mu = value(g, "alpha"), value(g, "mu")
        if not (a >= 3.0 and mu <= 0.1):
            continue
        t = tabulated(cal, a)
        if t is None:
            print(f"{a:5.2f} {mu:7.3g}  alpha not tabulated: skipped")
            continue
        i, clos = t
        mean = np.array([clos[n] for n in names])
        w, v = np.linalg.eigh(0.5 * (cov_all[i] + cov_all[i].T))
        root = v * np.sqrt(np.clip(w, 0.0, None))
        ok = unsteady = 0
        ds2s, detas = [], []
        for _ in range(samples):
            x = mean + root @ rng.standard_normal(6)
            c = dict(clos)
            c.update({n: float(x[j]) for j, n in enumerate(names)})
            r = solve_model(granlc, g, c, shape, scratch)
            if r.get("status") != "steady":
                unsteady += 1
                continue
            ds2, deta = r["S2"] - value(g, "S2"), r["eta_deg"] - value(g, "eta_deg")
            ds2s.append(ds2)
            detas.append(deta)
            ok += abs(ds2) <= DS2_MAX and abs(deta) <= DETA_MAX
        q = lambda z: (f"{np.median(z):+.3f} [{np.percentile(z, 5):+.3f}, {np.percentile(z, 95):+.3f}]"
                       if z else "n/a")
        print(f"{a:5.2f} {mu:7.3g} {ok / samples:6.1%} {unsteady / samples:8.1%} {q(ds2s):>28} {q(detas):>28}")
    shutil.rmtree(os.path.dirname(scratch), ignore_errors=True)
    print()


def main():
    argv = sys.argv[1:]
    samples, seed = 0, 1
    granlc = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "granlc")
    rest = []
    try:
        while argv:
            a = argv.pop(0)
            if a == "--samples":
                samples = int(argv.pop(0))
            elif a == "--seed":
                seed = int(argv.pop(0))
            elif a == "--granlc":
                granlc = argv.pop(0)
            else:
                rest.append(a)
    except (IndexError, ValueError):
        print("closing_check: --samples K and --seed S take an integer, --granlc a path", file=sys.stderr)
        return 2
    if samples < 0:
        print(f"closing_check: --samples must be >= 0, got {samples}", file=sys.stderr)
        return 2
    if samples > 0 and not os.access(granlc, os.X_OK):
        print(f"closing_check: --samples needs the granlc binary; not found at {granlc} (use --granlc PATH)",
              file=sys.stderr)
        return 2
    path = rest[0] if rest else "data/calibration-spheroids.h5"
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        print(f"closing_check: cannot open {path}: {e}", file=sys.stderr)
        return 2
    if "calibration" not in f or "runs" not in f["calibration"]:
        print(f"closing_check: {path} is not a granlc calibration file (no /calibration/runs)", file=sys.stderr)
        return 2
    cal = f["calibration"]
    runs = [cal["runs"][k] for k in sorted(cal["runs"].keys())]
    if not runs or "model_S2" not in runs[0]:
        print(f"closing_check: {path} has no model comparison (calibrate with --compare-model true)", file=sys.stderr)
        return 2
    print(f"closing check of {path} (shape {cal.attrs.get('shape', '?')}), {len(runs)} runs")
    hdr = (f"{'alpha':>5} {'mu_p':>7} {'S2 DEM':>14} {'S2 mod':>7} {'dS2':>7} {'eta DEM':>8} {'eta mod':>8} "
           f"{'d eta':>7} {'r':>6} {'w~ DEM':>7} {'w~ mod':>7} {'sqrtJSD':>7}  verdict")
    print(hdr)
    print("-" * len(hdr))
    failures, screening = [], 0
    rows = sorted(runs, key=lambda g: (value(g, "alpha"), value(g, "mu")))
    for g in rows:
        a, mu = value(g, "alpha"), value(g, "mu")
        s2, s2e, s2m = value(g, "S2"), value(g, "S2_err"), value(g, "model_S2")
        eta, etam = value(g, "eta_deg"), value(g, "model_eta_deg")
        ds2, deta = s2m - s2, etam - eta
        # the model's solver status (files before model_status was written: unknown)
        status = g["model_status"][()] if "model_status" in g else "unknown"
        status = status.decode() if isinstance(status, bytes) else str(status)
        steady = status == "steady"
        scr = a >= 3.0 and mu <= 0.1
        if scr:
            screening += 1
            ok = steady and abs(ds2) <= DS2_MAX and abs(deta) <= DETA_MAX
            verdict = "PASS" if ok else "FAIL"
            if not ok:
                why = "" if steady else f" (model {status}: no steady state to compare)"
                failures.append(f"alpha {a:g} mu_p {mu:g}: dS2 {ds2:+.3f}, d eta {deta:+.2f} deg{why}")
        else:
            verdict = "info"
        if not steady:
            verdict += f" ({status})"
        print(f"{a:5.2f} {mu:7.3g} {s2:7.4f}+-{s2e:5.3f} {s2m:7.4f} {ds2:+7.3f} {eta:8.2f} {etam:8.2f} {deta:+7.2f} "
              f"{value(g, 'r'):6.3f} {value(g, 'omega_tilde'):7.4f} {value(g, 'model_omega_tilde'):7.4f} "
              f"{value(g, 'sqrt_jsd_model'):7.4f}  {verdict}")
    print()
    alphas = cal["alpha"][()]
    k, klo, khi = cal["two_state/k"][()], cal["two_state/k_lo"][()], cal["two_state/k_hi"][()]
    print("two-state sharpness k per alpha (95 % interval):")
    for i, a in enumerate(alphas):
        print(f"  alpha {a:g}: k = {k[i]:.3g} [{klo[i]:.3g}, {khi[i]:.3g}]   (paper: about 1.75, independent of alpha)")
    print("tube model D_r = C_D X^(-nu), X = (6 phi alpha^2/pi) g(alpha, S2) (95 % interval):")
    for side in ("low", "high"):
        t = cal[f"tube/{side}"]
        print(f"  {side:4} friction ({int(t['points'][()])} runs): exponent -nu = {-t['nu'][0]:.3f} "
              f"[{-t['nu_hi'][0]:.3f}, {-t['nu_lo'][0]:.3f}], C_D = {t['cd'][0]:.3g}   "
              f"(paper: {'-2.2' if side == 'low' else '-1.41'})")
    print()
    if samples > 0:
        robustness(cal, rows, samples, seed, granlc)
    if screening == 0:
        print("no screening-regime point (alpha >= 3, mu_p <= 0.1) in this calibration: nothing to check")
        return 1
    if failures:
        print(f"screening regime: {len(failures)} of {screening} points FAIL (|dS2| <= {DS2_MAX}, |d eta| <= {DETA_MAX} deg):")
        for s in failures:
            print("  " + s)
        return 1
    print(f"screening regime: all {screening} points pass (|dS2| <= {DS2_MAX}, |d eta| <= {DETA_MAX} deg)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
