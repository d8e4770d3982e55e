"""S2(alpha) of the calibrated model at two interparticle frictions (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/s2_vs_alpha.py s2_vs_alpha.png

Solves the steady state of the calibrated closures (granlc solve --calibration) for aspect
ratios across the table's range 1.5-3 at mu_p = 0.01 and 1, prints the table and plots
S2 against alpha to the PNG given (default s2_vs_alpha.png).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import granlc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
CALIBRATION = os.path.join(HERE, "..", "..", "data", "calibration-spheroids.h5")
ALPHAS = np.linspace(1.5, 3.0, 7)
FRICTIONS = (0.01, 1.0)


def curves(calibration=CALIBRATION):
    """{mu_p: S2 at every alpha of ALPHAS}."""
    return {mu: np.array([granlc.solve(alpha=a, mu=mu, calibration=calibration)["S2"] for a in ALPHAS])
            for mu in FRICTIONS}


def plot(s2, png):
    fig, ax = plt.subplots(figsize=(3.4, 2.6))
    for mu, values in s2.items():
        ax.plot(ALPHAS, values, "o-", label=f"$\\mu_p$ = {mu:g}")
    ax.set_xlabel(r"aspect ratio $\alpha$")
    ax.set_ylabel(r"$S_2$")
    ax.legend(frameon=False)
    fig.tight_layout()
    fig.savefig(png, dpi=150)
    plt.close(fig)


def main(argv):
    png = argv[1] if len(argv) > 1 else "s2_vs_alpha.png"
    s2 = curves()
    print("alpha  " + "  ".join(f"S2(mu_p={mu:g})" for mu in FRICTIONS))
    for i, a in enumerate(ALPHAS):
        print(f"{a:5.2f}  " + "  ".join(f"{s2[mu][i]:13.6f}" for mu in FRICTIONS))
    plot(s2, png)
    print(f"wrote {png}")
    return s2


if __name__ == "__main__":
    main(sys.argv)
