"""Reading granlc result files (solve and dem layouts) for the figures.

A Run wraps one HDF5 file plus what the granlc command computed for it in C++ (the entry of
the job file: command, alpha, mu, shape, phi and "theory": the Maier-Saupe / Parsons-Lee
equilibrium at the run's alpha, phi and the Jeffery references; cli/plot/RunTheory.hpp).
Layouts: `granlc solve` (cli/SolveCommand.cpp) and `granlc dem` (docs/dem.md, "Output
layout"); names are shared where the quantity is the same. A dataset that a figure needs and
the file lacks is an InputError naming the file, the dataset and the figure kind.
"""
import math
import os

import h5py
import numpy as np

from errors import InputError


def _number(value):
    """A JSON number, or NaN for a missing/null entry."""
    return float("nan") if value is None else float(value)


class Run:
    def __init__(self, entry, kind):
        self.entry = entry
        self.path = entry["path"]
        self.kind = kind
        self.command = entry.get("command", "")
        self.alpha = _number(entry.get("alpha"))
        self.mu = _number(entry.get("mu"))
        self.shape = entry.get("shape", "")
        self.phi_config = _number(entry.get("phi"))
        self.theory = entry.get("theory") or {}
        self.name = os.path.basename(self.path)
        try:
            self.h5 = h5py.File(self.path, "r")
        except OSError as e:
            raise InputError(f"{self.path}: cannot open as HDF5 ({e})") from None

    def close(self):
        self.h5.close()

    def has(self, name):
        return name in self.h5

    def array(self, name):
        if name not in self.h5:
            raise InputError(f"{self.path}: missing dataset '{name}' (needed for --kind {self.kind})")
        return np.asarray(self.h5[name][()], dtype=float).ravel()

    def scalar(self, name):
        a = self.array(name)
        if a.size != 1:
            raise InputError(f"{self.path}: dataset '{name}' has {a.size} values, expected one")
        return float(a[0])

    def scalar_or(self, name, default=float("nan")):
        return self.scalar(name) if name in self.h5 else default

    def err(self, name):
        """The block-averaged standard error X_err of an observable (DEM), NaN if absent."""
        return self.scalar_or(name + "_err")

    def first(self, *names):
        """The first of several alternative dataset names present in the file."""
        for n in names:
            if n in self.h5:
                return n
        raise InputError(f"{self.path}: missing dataset {' or '.join(repr(n) for n in names)} "
                         f"(needed for --kind {self.kind})")

    def phi(self):
        """Measured packing fraction (DEM /observables/phi) or the configured one (solve)."""
        if "observables/phi" in self.h5:
            return self.scalar("observables/phi"), self.err("observables/phi")
        if math.isnan(self.phi_config):
            raise InputError(f"{self.path}: no /observables/phi and no phi in /config")
        return self.phi_config, float("nan")

    def need_theory(self, key):
        v = self.theory.get(key)
        if v is None:
            raise InputError(f"{self.path}: no equilibrium theory for this run "
                             f"({self.theory.get('error', 'alpha, phi or shape missing from /config')})")
        return v

    def pi(self):
        """Pi = |omega~| / (2 Dr~ U2 S2eq) (docs/model.md §2.5), with its standard error.
        Solve files store /observables/Pi; DEM files are evaluated here. None where S2eq = 0."""
        if "observables/Pi" in self.h5:
            v = self.scalar("observables/Pi")
            return (None, None) if math.isnan(v) else (v, float("nan"))
        w = self.scalar("observables/omega_tilde")
        dr = self.scalar("observables/dr")
        U2 = self.need_theory("U2")
        S2eq = self.need_theory("S2eq")
        if S2eq <= 1e-12 or dr <= 0:
            return None, None
        v = abs(w) / (2.0 * dr * U2 * S2eq)
        rel = math.hypot(self.err("observables/omega_tilde") / w if w else float("nan"),
                         self.err("observables/dr") / dr)
        return v, v * rel

    def label_alpha_mu(self):
        return fr"$\alpha$={self.alpha:g}, $\mu_p$={self.mu:g}"


def open_runs(entries, kind):
    if not entries:
        raise InputError(f"--kind {kind}: no input files")
    return [Run(e, kind) for e in entries]
