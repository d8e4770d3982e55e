"""The registry of figure kinds: name -> (function, description). `granlc plot --kind` offers
exactly these names (cli/PlotCommand.cpp keeps the same list; tests/cli/test_plot.cpp renders
every one)."""
import kinds_single as single
import kinds_sweep as sweep
import kinds_map as regime

KINDS = {
    "distribution": (lambda runs, w, h, d, job: single.distribution(runs, w, h, d),
                     "f̄(θ) on a log scale with the Maier–Saupe / Parsons–Lee line (paper Fig. 3a)"),
    "s2-alpha": (sweep.s2_alpha, "S2(α) coloured by μp with the Jeffery reference (Fig. 1b)"),
    "phi-alpha": (sweep.phi_alpha, "φ(α) coloured by μp (Fig. 1c)"),
    "omega-mu": (sweep.omega_mu, "ω̃(μp) by α with two-state fits and Jeffery values (Fig. 2a)"),
    "omega-profile": (lambda runs, w, h, d, job: single.omega_profile(runs, w, h, d),
                      "ω̃(ϑ) profiles with the director angle marked (Fig. 2b)"),
    "pi-mu": (sweep.pi_mu, "Π(μp) with the Π = 1 line (Fig. 2c)"),
    "deviation": (sweep.deviation, "|S2 − S2eq|/S2 against Π (Fig. 4)"),
    "jsd-map": (sweep.jsd_map, "√JSD against equilibrium over (α, μp) (SI)"),
    "autocorrelation": (lambda runs, w, h, d, job: single.autocorrelation(runs, w, h, d),
                        "orientational autocorrelation C(Δγ) with its fit (SI)"),
    "transients": (lambda runs, w, h, d, job: single.transients(runs, w, h, d),
                   "S2(γ), η(γ), r(γ) (SI)"),
    "biaxiality": (sweep.biaxiality, "biaxiality r against α and Π (SI)"),
    "map": (regime.regime_map, "regime map of a granlc map file: Π with Π = 1, |S2 − S2eq|/S2, √JSD over (α, μp), DEM runs overlaid (Figs. 2–4)"),
    "pi-collapse": (regime.pi_collapse, "|S2 − S2eq|/S2 against Π: model lines from map files, the tables' DEM runs as markers (Fig. 4)"),
}


def make(kind, runs, width, height, dpi, job):
    from errors import InputError
    if kind not in KINDS:
        raise InputError(f"--kind {kind}: unknown kind (one of {', '.join(KINDS)})")
    return KINDS[kind][0](runs, width, height, dpi, job)
