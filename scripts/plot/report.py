"""`granlc report DIR`: one self-contained HTML page (figures embedded as base64 PNG) with the
figures and tables of a directory of granlc result files.

Sections: the figures that the files support (every kind of kinds.py whose datasets are
present in at least one run), the configurations, the measured values with their standard
errors (X ± X_err), and diagnostics (solver status and warnings, DEM Newton failures and
overlaps, files that are not granlc results). A small inline script checks on load that
every figure decoded and writes the count into #granlc-figure-check (and marks a broken
figure in red), so a reader — or a headless browser — sees at once if one is missing.
"""
import base64
import datetime
import html
import math
import os

import h5py
import numpy as np

import kinds
from errors import InputError
from runs import Run

REQUIRES = {
    "distribution": [("distribution/theta_deg", "distribution/f_bar")],
    "s2-alpha": [("observables/S2",)],
    "phi-alpha": [("observables/phi",)],
    "omega-mu": [("observables/omega_tilde",)],
    "omega-profile": [("profile/theta_deg", "profile/omega_tilde", "observables/eta_deg")],
    "pi-mu": [("observables/Pi",), ("observables/omega_tilde", "observables/dr")],
    "deviation": [("observables/S2", "observables/Pi"), ("observables/S2", "observables/omega_tilde", "observables/dr")],
    "jsd-map": [("distribution/f_tilde",)],
    "autocorrelation": [("autocorrelation/dgamma", "autocorrelation/C", "autocorrelation/C_fit")],
    "transients": [("transients/strain", "transients/S2", "transients/eta_deg"),
                   ("history/strain", "history/S2", "history/eta_deg")],
    "biaxiality": [("observables/r",)],
    "map": [("map/alpha", "map/up/Pi")],
    "pi-collapse": [("map/alpha", "map/up/Pi")],
}

CHECK_SCRIPT = """
<script>
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('img.granlc-figure');
  var ok = 0;
  imgs.forEach(function (im) {
    if (im.complete && im.naturalWidth > 0) { ok += 1; }
    else { im.parentNode.classList.add('broken'); }
  });
  var m = document.getElementById('granlc-figure-check');
  m.textContent = 'figures loaded: ' + ok + ' of ' + imgs.length;
  m.setAttribute('data-loaded', String(ok));
  m.setAttribute('data-total', String(imgs.length));
  m.className = ok === imgs.length ? 'ok' : 'bad';
});
</script>
"""

STYLE = """
<style>
body { font-family: sans-serif; margin: 1.5em auto; max-width: 70em; color: #222; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; border-bottom: 1px solid #ccc; margin-top: 1.6em; }
figure { display: inline-block; margin: 0.5em; vertical-align: top; max-width: 32em; }
figure img { width: 100%; border: 1px solid #eee; }
figure.broken { outline: 3px solid #c00; }
figcaption { font-size: 0.85em; }
table { border-collapse: collapse; font-size: 0.8em; margin: 0.5em 0; }
td, th { border: 1px solid #ccc; padding: 0.15em 0.5em; text-align: right; }
th { background: #f3f3f3; } td.l, th.l { text-align: left; }
#granlc-figure-check.ok { color: #060; } #granlc-figure-check.bad { color: #c00; font-weight: bold; }
.note { color: #666; font-size: 0.85em; }
</style>
"""


def esc(x):
    return html.escape(str(x))


def fmt(v):
    if v is None:
        return ""
    if isinstance(v, (bytes, np.bytes_)):
        v = v.decode("utf-8", "replace")
    if isinstance(v, str):
        return v
    try:
        f = float(v)
    except (TypeError, ValueError):
        return str(v)
    if math.isnan(f):
        return "n/a"
    if f == int(f) and abs(f) < 1e6:
        return str(int(f))
    return f"{f:.5g}"


def with_err(v, e):
    if e is None or (isinstance(e, float) and math.isnan(e)):
        return fmt(v)
    return f"{fmt(v)} ± {fmt(e)}"


def table(header, rows, left=1):
    out = ["<table><tr>"]
    out += [f'<th class="{"l" if i < left else ""}">{esc(h)}</th>' for i, h in enumerate(header)]
    out.append("</tr>")
    for r in rows:
        out.append("<tr>" + "".join(f'<td class="{"l" if i < left else ""}">{esc(c)}</td>'
                                    for i, c in enumerate(r)) + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def supports(run, kind):
    return any(all(run.has(n) for n in alt) for alt in REQUIRES[kind])


def scalars(h5, group):
    """Scalar datasets of a group: {name: value}, in creation order."""
    out = {}
    if group not in h5 or not isinstance(h5[group], h5py.Group):
        return out
    for k, d in h5[group].items():
        if isinstance(d, h5py.Dataset) and d.size == 1 and d.dtype.kind in "fiu":
            out[k] = float(np.asarray(d[()]).ravel()[0])
    return out


def other_scalars(path):
    """Scalar results of a granlc file that is not a run (equilibrium, jeffery, calibration...)."""
    out = {}
    try:
        with h5py.File(path, "r") as h5:
            for g in h5:
                if g == "config":
                    continue
                if isinstance(h5[g], h5py.Group):
                    for k, v in scalars(h5, g).items():
                        out[f"{g}/{k}"] = v
    except OSError as e:
        out["error"] = str(e)
    return out


def config_attrs(h5):
    if "config" not in h5:
        return {}
    return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in h5["config"].attrs.items()
            if k not in ("config_toml",)}


def figures_section(runs, job, notes):
    parts = []
    for kind, (_, desc) in kinds.KINDS.items():
        sel = [r for r in runs if supports(r, kind)]
        if not sel:
            continue
        for r in sel:
            r.kind = kind
        try:
            p = kinds.make(kind, sel, job["width"], 0, job["dpi"], job)
            png = p.image_bytes("png", job["dpi"])
        except InputError as e:
            notes.append(f"figure {kind} not drawn: {e}")
            continue
        b64 = base64.b64encode(png).decode("ascii")
        files = ", ".join(r.name for r in sel)
        parts.append(f'<figure id="fig-{esc(kind)}"><img class="granlc-figure" alt="{esc(kind)}" '
                     f'src="data:image/png;base64,{b64}">'
                     f"<figcaption><b>{esc(kind)}</b>: {esc(desc)}. Files: {esc(files)}"
                     + (f"<br><span class='note'>{esc('; '.join(p.notes))}</span>" if p.notes else "")
                     + "</figcaption></figure>")
    return parts


def build(job):
    d = job["dir"]
    runs = [Run(e, "report") for e in job["runs"]]
    others = job.get("others", [])
    skipped = job.get("skipped", [])
    if not runs and not others:
        raise InputError(f"{d}: no granlc result files to report on")
    notes = []
    try:
        figs = figures_section(runs, job, notes)
        body = []
        now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        body.append(f"<h1>granlc report: {esc(d)}</h1>")
        body.append(f"<p>{len(runs)} runs, {len(others)} other result files, generated {esc(now)} by "
                    f"granlc {esc(job.get('version', ''))}. "
                    f"<span id='granlc-figure-check' data-listed='{len(figs)}'>figures listed: {len(figs)}</span></p>")
        body.append("<h2>Figures</h2>")
        body += figs if figs else ["<p class='note'>No figure applies to these files.</p>"]

        # configurations
        keys = ["command", "shape", "alpha", "mu", "phi"]
        extra = []
        for r in runs:
            for k in config_attrs(r.h5):
                if k not in keys and k not in extra and k not in ("granlc_version", "created_utc"):
                    extra.append(k)
        extra = extra[:12]
        body.append("<h2>Configurations</h2>")
        rows = []
        for r in runs:
            c = config_attrs(r.h5)
            rows.append([r.name] + [fmt(c.get(k)) for k in keys + extra])
        body.append(table(["file"] + keys + extra, rows))
        if len(extra) == 12:
            body.append("<p class='note'>Further parameters: see /config of each file.</p>")

        # measured values
        body.append("<h2>Measured values</h2><p class='note'>value ± block-averaged standard error where "
                    "the file has X_err; Pi from the file or |omega~|/(2 Dr~ U2 S2eq) (docs/model.md §2.5); "
                    "S2eq and sqrt(JSD) against the Maier–Saupe / Parsons–Lee equilibrium at the run's alpha, phi.</p>")
        cols = []
        for r in runs:
            for k in scalars(r.h5, "observables"):
                if not k.endswith("_err") and k not in cols:
                    cols.append(k)
        rows = []
        for r in runs:
            s = scalars(r.h5, "observables")
            try:
                pi = r.pi()[0] if (r.has("observables/Pi") or (r.has("observables/omega_tilde") and r.has("observables/dr"))) else None
            except InputError:
                pi = None
            rows.append([r.name] + [with_err(s.get(k), s.get(k + "_err")) for k in cols]
                        + [fmt(r.theory.get("S2eq")), fmt(pi), fmt(r.theory.get("sqrt_jsd"))])
        body.append(table(["file"] + cols + ["S2eq (theory)", "Pi", "sqrt(JSD)"], rows))

        # diagnostics
        body.append("<h2>Diagnostics</h2>")
        rows = []
        for r in runs:
            h = r.h5
            items = []
            if "solution" in h:
                a = h["solution"].attrs
                items.append(f"status {fmt(a.get('status', ''))}, L {fmt(a.get('L', ''))}")
            if "observables/tail" in h:
                items.append(f"tail {fmt(r.scalar('observables/tail'))}")
            if "solver" in h and h["solver"].attrs.get("warnings"):
                w = h["solver"].attrs["warnings"]
                w = w.decode() if isinstance(w, bytes) else w
                if w.strip():
                    items.append("warnings: " + w.strip().replace("\n", "; "))
            for ds, label in (("timeseries/newton_failures", "Newton failures (max)"),
                              ("timeseries/max_overlap", "max overlap"), ("timeseries/sliding_fraction", "sliding fraction (last)")):
                if ds in h:
                    a = np.asarray(h[ds][()], dtype=float)
                    if a.size:
                        items.append(f"{label} {fmt(a[-1] if 'last' in label else np.nanmax(a))}")
            if r.theory.get("error"):
                items.append("theory: " + r.theory["error"])
            rows.append([r.name, r.command, "; ".join(items) or "—"])
        for o in others:
            rows.append([os.path.basename(o["path"]), o.get("command", ""),
                         "; ".join(f"{k} = {fmt(v)}" for k, v in list(other_scalars(o["path"]).items())[:20]) or "—"])
        for s in skipped:
            rows.append([os.path.basename(s["path"]), "(skipped)", s["reason"]])
        for n in notes:
            rows.append(["", "", n])
        body.append(table(["file", "command", "diagnostics"], rows, left=3))

        page = ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
                f"<title>granlc report: {esc(d)}</title>{STYLE}</head><body>\n"
                + "\n".join(body) + CHECK_SCRIPT + "</body></html>\n")
    finally:
        for r in runs:
            r.close()
    out = job["out"]
    tmp = out + f".tmp.{os.getpid()}"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(page)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return {"report": out, "figures": len(figs), "runs": len(runs), "others": len(others),
            "skipped": len(skipped), "notes": notes}
