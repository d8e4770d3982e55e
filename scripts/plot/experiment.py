"""The figure of `granlc compare-experiment` (paper Fig. 3c): the measured in-plane histogram
p(θ_2d) against the 2D projection g(θ_2d) of the equilibrium distribution at the measured φ,
shifted to the measured mean angle, with the band between φ and φ(1 + uncertainty).
All numbers come from the command (job["experiment"]); this only draws and writes CSV."""
import numpy as np

from style import Plot


def plot(job):
    e = job["experiment"]
    p = Plot("compare-experiment", job["width"], job["height"] or 2.6, dpi=job["dpi"])
    ax = p.ax()
    th, dens = np.asarray(e["hist_theta_deg"]), np.asarray(e["hist_density"])
    tt, g = np.asarray(e["theory_theta_deg"]), np.asarray(e["g"])
    gu = np.asarray(e["g_upper"]) if e.get("g_upper") else None
    if gu is not None:
        ax.fill_between(tt, np.minimum(g, gu), np.maximum(g, gu), color="C3", alpha=0.25, lw=0,
                        label=fr"$\phi$ to $\phi(1+{e['phi_uncertainty']:g})$")
        p.add(0, "theory g at phi*(1+uncertainty) [1/deg]", tt, gu)
    ax.plot(tt, g, "-", color="C3", lw=1.0,
            label=fr"theory $\alpha$={e['alpha']:g}, $\phi$={e['phi']:g}")
    p.add(0, "theory g [1/deg]", tt, g)
    ax.plot(th, dens, "o", color="k", ms=2.5, label=fr"experiment, $\sqrt{{JSD}}$={e['sqrt_jsd']:.3f}")
    p.add(0, "experiment density [1/deg]", th, dens)
    ax.axvline(e["mean_angle_deg"], color="0.5", lw=0.5, ls=":")
    ax.set_xlim(-90, 90)
    p.label(0, r"$\theta_{2d}$ (deg)", r"$p(\theta_{2d})$ (deg$^{-1}$)")
    p.note(f"sqrt_jsd = {e['sqrt_jsd']!r}; mean angle = {e['mean_angle_deg']!r} deg")
    ax.legend(loc="upper left")
    return p.save(job["out"], job["dpi"])
