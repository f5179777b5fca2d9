"""grainlab compare, part 3: the PNGs, index.html and compare.json (docs/compare.md)."""
import html
import json
import math
import os

import numpy as np
import matplotlib.pyplot as plt

from grainlab_plot import _save
from compare_metrics import GRID_POINTS, fabric_curve, last_stage, shear_curve

CURVES = [("q", "deviator stress q (kPa)", 1e-3, "curve_q.png"),
          ("u", "excess pore pressure u (kPa)", 1e-3, "curve_u.png"),
          ("p_eff", "mean effective stress p' (kPa)", 1e-3, "curve_p_eff.png"),
          ("sin_phi", "sin(phi')", 1.0, "curve_sin_phi.png")]
FABRIC = [("a_r_d", "fabric $a^r_d$"), ("a_n_d", "normal force $a^n_d$"),
          ("a_t_d", "tangential force $a^t_d$")]


# ------------------------------------------------------------------------ PNGs

def _style(k, variant, reference):
    if variant is reference:
        return dict(color="black", lw=2.8, zorder=10, label=f"{variant.label} (reference)")
    if variant.failed():  # dashed, with markers: a partial curve may be a single row
        return dict(color=f"C{k % 10}", lw=1.2, ls="--", marker="x", ms=5,
                    label=variant.label + " (failed)")
    return dict(color=f"C{k % 10}", lw=1.2, label=variant.label)


def drawable(variants, reference, notes):
    """Variants whose shear curves are drawn: all with curves, except a failed one that
    stopped before the reference's shear stage (its last stage is not a shear)."""
    shear = last_stage(reference.run)
    out = []
    for v in variants:
        if not v.has_curves():
            continue
        if v.failed() and last_stage(v.run) != shear:
            notes.append(f"curves of {v.label}: failed in stage_index {last_stage(v.run):g}, "
                         f"before the shear (stage_index {shear:g}); not drawn")
            continue
        out.append(v)
    return out


def plot_curves(variants, reference, out, written, notes):
    with_curves = drawable(variants, reference, notes)
    for column, ylabel, scale, name in CURVES:
        drawn = [(k, v, shear_curve(v.run, column)) for k, v in enumerate(with_curves)]
        drawn = [(k, v, c) for k, v, c in drawn if c is not None and len(c[0])]
        if not drawn:
            notes.append(f"{name}: no variant has the macro column {column}")
            continue
        fig, ax = plt.subplots(figsize=(8, 5))
        for k, v, (ea, y) in drawn:
            ax.plot(100 * ea, scale * y, **_style(k, v, reference))
        ax.set_xlabel("axial strain (%)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{ylabel.split(' (')[0]}: shear stage")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        _save(fig, out, name, written)
    plot_fabric(with_curves, reference, out, written, notes)


def plot_fabric(variants, reference, out, written, notes):
    drawn = [(k, v) for k, v in enumerate(variants)
             if any(fabric_curve(v.run, c) is not None for c, _ in FABRIC)]
    if not drawn:
        return notes.append("curve_a_d.png: no variant has /series/fabric")
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), sharex=True)
    for ax, (c, title) in zip(axes, FABRIC):
        for k, v in drawn:
            cur = fabric_curve(v.run, c)
            if cur is not None:
                ax.plot(100 * cur[0], cur[1], **_style(k, v, reference))
        ax.set_title(title)
        ax.set_xlabel("axial strain (%)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("deviatoric coefficient $a_d$")
    axes[0].legend(fontsize=7)
    _save(fig, out, "curve_a_d.png", written)


def plot_pareto(rows, front, reference, out, written, notes):
    """rows: [(variant, cost, err)] with both numbers. err 0 cannot sit on a log axis:
    such points are drawn at a floor a decade below the smallest positive error."""
    if not rows:
        return notes.append("pareto.png: no variant has both a cost and an error")
    positive = [e for _, _, e in rows if e > 0]
    floor = min(positive) / 10 if positive else 1e-6
    fig, ax = plt.subplots(figsize=(8, 5.5))
    xs = [c for _, c, _ in rows]
    ys = [e if e > 0 else floor for _, _, e in rows]
    on = [i in front for i in range(len(rows))]
    ax.scatter([x for x, f in zip(xs, on) if not f], [y for y, f in zip(ys, on) if not f],
               color="grey", s=30, label="dominated")
    fx = [xs[i] for i in front]
    fy = [ys[i] for i in front]
    ax.plot(fx, fy, "-o", color="C3", lw=2, ms=8, label="Pareto front (non-dominated)")
    for (v, c, e), x, y in zip(rows, xs, ys):
        text = v.label + (" [err = 0]" if e == 0 else "")
        ax.annotate(text, (x, y), textcoords="offset points", xytext=(5, 5), fontsize=7)
        if v is reference:
            ax.scatter([x], [y], marker="*", s=260, color="black", zorder=5, label="reference")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("cost: wall time (s)")
    ax.set_ylabel("error err (relative)")
    if not positive or min(ys) == floor:
        ax.axhline(floor, color="grey", lw=0.6, ls=":")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    _save(fig, out, "pareto.png", written)


# ------------------------------------------------------------------------ numbers

def fmt(x, unit=""):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if isinstance(x, (int, np.integer)):
        return f"{x}{unit}"
    return f"{x:.4g}{unit}"


def fmt_bytes(x):
    return "-" if x is None else f"{x / 2**20:.1f} MiB"


def fmt_pct(x):
    return "-" if x is None else f"{100 * x:.1f} %"


# ------------------------------------------------------------------------ HTML

def _table(head, rows):
    h = "".join(f"<th>{html.escape(c)}</th>" for c in head)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{h}</tr>{body}</table>"


def _e(s):
    return html.escape(str(s))


def fluid_columns_text(c):
    """The fluid_<id> wall columns' seconds, their share of the loop, their ratio to
    fluid_time (the cross-check)."""
    if c["fluid_wall_columns"] is None:
        return "-"
    extra = [fmt_pct(c["fluid_share_columns"])] if c["fluid_share_columns"] is not None else []
    if c["fluid_columns_over_fluid_time"] is not None:
        extra.append(f"{c['fluid_columns_over_fluid_time']:.3g} x fluid_time")
    return fmt(c["fluid_wall_columns"], " s") + (f" ({', '.join(extra)})" if extra else "")


def status_text(v):
    if v.failed():
        extra = "" if v.run is not None else (f"; {v.read_problem}" if v.read_problem
                                              else "; no results.h5")
        return f"<b>FAILED</b> (exit {v.exit_code()}): {_e(v.message() + extra)}"
    if not v.has_curves():
        return "no curves" + (" (no results.h5)" if v.run is None else " (no /series/macro)")
    return "ok"


CSS = ("body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em}"
       "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;"
       "padding:3px 7px;font-size:90%;text-align:left}th{background:#eee}"
       "img{max-width:100%;border:1px solid #ddd;margin:0.3em 0}.ref{font-weight:bold}")


def write_html(path, report, variants, reference, written, notes):
    err_rows, cost_rows = [], []
    for v, r in zip(variants, report["variants"]):
        e, c = r["error"] or {}, r["cost"]
        name = f"<span class='ref'>{_e(v.label)} (reference)</span>" if v is reference else _e(v.label)
        cost_rows.append([name, _e(r["label_source"]), _e(v.results), status_text(v),
                          fmt(c["wall_time"], " s"),
                          _e(c["source"] or "none (no /series/stages, no status.json)"),
                          fmt(c["time_per_step"], " s"), fmt(c["time_per_particle_step"], " s"),
                          fmt_pct(c["fluid_share"]),
                          fluid_columns_text(c),
                          fmt_bytes(c["peak_rss"])])
        if r["in_errors"]:
            err_rows.append([name, fmt(e.get("err_q")), fmt(e.get("err_u")), fmt(e.get("err_peak_q")),
                             fmt(e.get("err")), fmt(e.get("peak_q"), " Pa"),
                             f"{fmt(100 * e['strain_lo'])} - {fmt(100 * e['strain_hi'])} %"
                             if "strain_lo" in e else "-",
                             _e("; ".join(x for x in (e.get("note"), e.get("note_u")) if x))])
        else:
            err_rows.append([name, "-", "-", "-", "-", "-", "-",
                             "excluded: " + ("failed" if v.failed() else "no curves")])
    front = [report["variants"][i]["label"] for i in report["pareto"]["front"]]
    pngs = [os.path.basename(w) for w in written]
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>grainlab compare</title>"
             f"<style>{CSS}</style></head><body>",
             "<h1>grainlab compare</h1>",
             f"<p>{len(variants)} variants. Reference: <b>{_e(reference.label)}</b> "
             f"({_e(reference.results)}), chosen by {_e(report['reference']['rule'])}.</p>",
             "<h2>Cost</h2>",
             _table(["variant", "label from", "results", "status", "wall time", "from",
                     "time / step (shear)", "time / particle-step", "fluid share (stages)",
                     "fluid couplings (fluid_<id> wall columns)", "peak memory"], cost_rows),
             "<p>Wall time: the sum of <code>/series/stages/wall_time</code>, else status.json "
             "<code>wall_seconds</code>. Time per step: <code>loop_time / stage_steps</code> of the "
             "shear stage; per particle-step: divided by its particles. Fluid share: "
             "<code>fluid_time / loop_time</code> over the shear stage; the field solvers' own "
             "<code>wall_gather + wall_solve + wall_apply</code> over the same stage in the next "
             "column. Peak memory: max <code>peak_rss</code>, else status.json "
             "<code>max_rss_bytes</code>.</p>",
             "<h2>Error against the reference</h2>",
             _table(["variant", "err_q", "err_u", "err_peak_q", "err", "peak q", "strain compared",
                     "notes"], err_rows),
             f"<p>Both shear curves (last stage_index) are interpolated linearly onto a common grid of "
             f"{GRID_POINTS} evenly spaced axial strains spanning the strain range the two share. "
             "err_q = RMS(q - q_ref) / max|q_ref|, err_u = RMS(u - u_ref) / max|u_ref| (skipped when "
             "the reference has no u or u = 0), err_peak_q = |peak q - peak q_ref| / |peak q_ref| "
             "(the maximum of each interpolated curve over the common range), err = the largest of "
             "those present. Failed variants and variants without curves are excluded.</p>",
             "<h2>Pareto: error against cost</h2>",
             "<p>Non-dominated (no other variant at least as cheap and as accurate and better in one), cheapest first: "
             + (", ".join(f"<b>{_e(x)}</b>" for x in front) or "none") + ".</p>",
             f"<p>Not in the chart (no cost or no error): "
             f"{_e(', '.join(report['pareto']['left_out']) or 'none')}. An error of exactly 0 is drawn "
             "a decade below the smallest positive one (marked err = 0).</p>",
             ("<img src='pareto.png' alt='pareto.png'>" if "pareto.png" in pngs else ""),
             "<h2>Curves (shear stage)</h2>"]
    for p in (x for x in pngs if x != "pareto.png"):
        parts.append(f"<h3>{_e(p)}</h3><img src='{_e(p)}' alt='{_e(p)}'>")
    if notes:
        parts.append("<h2>Skipped</h2><ul>" + "".join(f"<li>{_e(n)}</li>" for n in notes) + "</ul>")
    parts.append("<p>All numbers of this page: <a href='compare.json'>compare.json</a>.</p>"
                 "</body></html>")
    with open(path, "w") as f:
        f.write("\n".join(parts) + "\n")


def write_json(path, report):
    def clean(x):
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        if isinstance(x, float) and not math.isfinite(x):
            return None
        return x
    with open(path, "w") as f:
        json.dump(clean(report), f, indent=2)
