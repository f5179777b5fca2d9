#!/usr/bin/python3
"""PNG plots from one or more grainlab results.h5 files (layout: docs/results.md).

    grainlab_plot.py FILE [FILE ...] --out DIR [--labels a,b,...] [--all-stages]

Writes whatever the files hold (a plot whose groups no file has is skipped with a note):
  q_volumetric_strain.png  q and volumetric strain vs axial strain      (/series/macro)
  sin_phi.png              sin(phi') vs axial strain                     (/series/macro)
  phi_max_vs_b.png         max phi' (deg) vs mean b of the shear, 1 point per file
  I_uf.png                 unbalanced force index vs axial strain
  p_u.png                  p' and pore pressure u vs axial strain
  stress_path.png          effective stress path q vs p' (undrained: Figs. 7b, 8b)
  fabric_ad.png            a_d of a^r, a^n, a^t vs axial strain (Fig. 17)  (/series/fabric)
  sff.png                  SFF vs Love-Weber sin(phi') (Fig. 18)           (/series/sff)
  strong_weak.png          principal fabric of strong/weak networks (Fig. 20)
  force_chains_<run>.png   strong network of the last snapshot in two planes (Fig. 19)
  hist_<run>_<state>.png   3D polar surfaces r = value of /histograms/<state> (Figs. 14-16)
  fluid.png                a field solver per coupling (/series/fluid_<id>): pore pressure u
                           and its spread over the cells, the solver's work (PISO pressure
                           iterations or CVODE steps) and the fluid's wall time a coupling
  summary.json             per file: peak q, max phi', mean b, ... (the numbers plotted)

Macro curves show the last stage (the shear) when the series has several stages
(stage_index); --all-stages shows every row. Runs are labelled by --labels, else by the
experiment name in /meta config_json, else by the file's folder.
Exit status: 0 done, 2 bad input (unreadable file, wrong --labels), 1 failure while plotting.
"""
import argparse
import json
import math
import os
import re
import sys

try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import cm
    import h5py
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.exit(f"grainlab_plot: needs numpy, matplotlib and h5py ({e}); "
             "on Debian: apt-get install python3-numpy python3-matplotlib python3-h5py "
             "and run with /usr/bin/python3")

HIST_KINDS = [("normals", "contact normals E"), ("mean_fn", "mean normal force"),
              ("mean_ft", "mean tangential force")]
# b is ill-defined while sigma_1 ~ sigma_3: the mean b skips the first 1 % of shear strain.
B_SKIP_STRAIN = 0.01


class InputProblem(Exception):
    """A file or argument the user must fix (exit status 2)."""


class Run:
    """One results.h5 read into memory: series columns, histograms, metadata."""

    def __init__(self, path):
        self.path = path
        self.series = {}      # group -> {column: 1-D array}, columns of equal length
        self.histograms = {}  # state label -> {kind: 18x36 array, "attrs": {...}}
        self.meta = {}
        try:
            with h5py.File(path, "r") as f:
                self._read(f)
        except (OSError, KeyError, ValueError) as e:
            raise InputProblem(f"{path}: cannot read as a grainlab results file ({e})") from e

    def _read(self, f):
        if "meta" in f:
            self.meta = {k: _text(v) for k, v in f["meta"].attrs.items()}
        if "series" in f:
            for name, g in _groups(f["series"]):
                cols = {}
                order = _text(g.attrs.get("columns", "")).split(",") if "columns" in g.attrs else []
                names = [c for c in order if c in g] or [k for k in g if isinstance(g[k], h5py.Dataset)]
                for c in names:
                    d = g[c]
                    if isinstance(d, h5py.Dataset) and d.ndim == 1:
                        cols[c] = np.asarray(d[...], dtype=float)
                if cols:
                    # a run killed inside a block write may leave one column longer
                    n = min(len(v) for v in cols.values())
                    self.series[name] = {k: v[:n] for k, v in cols.items()}
        self.chains = None  # last snapshot: particle centres and touching pairs
        if "snapshots" in f and len(f["snapshots"]):
            g = f["snapshots"][sorted(f["snapshots"].keys())[-1]]
            if "position" in g and "contacts/nodes" in g and "contacts/fn" in g:
                self.chains = {"x": np.asarray(g["position"][...], dtype=float),
                               "nodes": np.asarray(g["contacts/nodes"][...], dtype=int),
                               "fn": np.asarray(g["contacts/fn"][...], dtype=float),
                               "label": _text(g.attrs.get("label", "")),
                               "radius": np.asarray(g["radius"][...], dtype=float)}
        if "histograms" in f:
            for label, g in f["histograms"].items():
                if not isinstance(g, h5py.Group):
                    continue
                h = {k: np.asarray(g[k][...], dtype=float) for k, _ in HIST_KINDS
                     if k in g and g[k].ndim == 2}
                if h:
                    h["attrs"] = {k: _text(v) for k, v in g.attrs.items()}
                    self.histograms[label] = h

    def experiment(self):
        try:
            return json.loads(self.meta.get("config_json", "{}")).get("experiment")
        except (ValueError, AttributeError):
            return None

    def col(self, group, column):
        return self.series.get(group, {}).get(column)


def _text(v):
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray) and v.shape == ():
        return v.item()
    return v


def _groups(g, prefix=""):
    """Series groups, nested ones as 'a/b'."""
    for k, v in g.items():
        if isinstance(v, h5py.Group):
            if any(isinstance(x, h5py.Dataset) for x in v.values()):
                yield prefix + k, v
            yield from _groups(v, prefix + k + "/")


def labels_for(runs, given):
    if given is not None:
        labels = [s.strip() for s in given.split(",")]
        if len(labels) != len(runs):
            raise InputProblem(f"--labels has {len(labels)} names for {len(runs)} files")
        return labels
    labels = []
    for r in runs:
        folder = os.path.basename(os.path.dirname(os.path.abspath(r.path)))
        stem = os.path.splitext(os.path.basename(r.path))[0]
        labels.append(r.experiment() or (folder if stem == "results" else stem))
    # several runs of one experiment (a b-sweep with --set): tell them apart by folder,
    # then by position
    def dedupe(labels, rename):
        counts = {l: labels.count(l) for l in labels}
        return [rename(i, l) if counts[l] > 1 else l for i, l in enumerate(labels)]
    folder = lambda i: os.path.basename(os.path.dirname(os.path.abspath(runs[i].path)))
    labels = dedupe(labels, lambda i, l: f"{l} ({folder(i)})")
    return dedupe(labels, lambda i, l: f"{l} #{i + 1}")


def shear_rows(run, all_stages):
    """Row mask of /series/macro: the last stage unless all stages are wanted."""
    m = run.series.get("macro")
    if not m:
        return None
    n = len(next(iter(m.values())))
    mask = np.ones(n, dtype=bool)
    st = m.get("stage_index")
    if not all_stages and st is not None and n:
        mask = st == np.nanmax(st)
    return mask


def macro(run, column, mask):
    v = run.col("macro", column)
    return None if v is None else v[mask]


def summarize(run, label, mask):
    s = {"label": label, "file": run.path}
    ea, q = macro(run, "axial_strain", mask), macro(run, "q", mask)
    if ea is not None and q is not None and np.isfinite(q).any():
        k = int(np.nanargmax(q))
        s.update(peak_q=float(q[k]), axial_strain_at_peak_q=float(ea[k]))
    sp = macro(run, "sin_phi", mask)
    if sp is not None and np.isfinite(sp).any():
        mx = float(np.nanmax(sp))
        s.update(max_sin_phi=mx, max_phi_deg=math.degrees(math.asin(max(-1.0, min(1.0, mx)))))
        if ea is not None:
            s["axial_strain_at_max_phi"] = float(ea[int(np.nanargmax(sp))])
    b = mean_b(run, mask)
    if b is not None:
        s["b_mean"] = b
    ev = macro(run, "volumetric_strain", mask)
    if ev is not None and len(ev):
        s.update(final_volumetric_strain=float(ev[-1]), min_volumetric_strain=float(np.nanmin(ev)))
    u = macro(run, "u", mask)
    if u is not None and ea is not None and np.isfinite(u).any() and np.nanmax(np.abs(u)) > 0:
        kmin, kmax = int(np.nanargmin(u)), int(np.nanargmax(u))
        s.update(u_max=float(u[kmax]), axial_strain_at_u_max=float(ea[kmax]),
                 u_min=float(u[kmin]), axial_strain_at_u_min=float(ea[kmin]),
                 final_u=float(u[-1]), final_axial_strain=float(ea[-1]))
        if q is not None:
            s["final_q"] = float(q[-1])
    iu = macro(run, "I_uf", mask)
    if iu is not None and np.isfinite(iu).any():
        s["max_I_uf"] = float(np.nanmax(iu))
    lw, sff = run.col("sff", "sin_phi_lw"), run.col("sff", "sin_phi_sff")
    if lw is not None and sff is not None:
        ok = np.abs(lw) > 1e-12
        if ok.any():
            s["max_sff_relative_difference"] = float(np.nanmax(np.abs(sff[ok] - lw[ok]) / np.abs(lw[ok])))
    return s


def mean_b(run, mask):
    """Mean b over the shear, skipping its first B_SKIP_STRAIN of axial strain."""
    ea = macro(run, "axial_strain", mask)
    b = macro(run, "b", mask)
    if b is None:
        s1, s2, s3 = (macro(run, c, mask) for c in ("sigma_1", "sigma_2", "sigma_3"))
        if s1 is None or s2 is None or s3 is None:
            return None
        with np.errstate(invalid="ignore", divide="ignore"):
            b = (s2 - s3) / (s1 - s3)
    if ea is not None and len(ea):
        late = (ea - ea[0]) >= B_SKIP_STRAIN
        if late.any():
            b = b[late]
    b = b[np.isfinite(b)]
    return float(np.mean(b)) if len(b) else None


# ---------------------------------------------------------------------------- plots

def _save(fig, out, name, written):
    path = os.path.join(out, name)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    written.append(path)


def _have(runs, group, *cols):
    return [i for i, r in enumerate(runs) if all(r.col(group, c) is not None for c in cols)]


def plot_q_ev(runs, labels, masks, out, written, notes):
    idx = _have(runs, "macro", "axial_strain", "q")
    if not idx:
        return notes.append("q_volumetric_strain.png: no file has macro axial_strain and q")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 8), sharex=True)
    for i in idx:
        r, m = runs[i], masks[i]
        ea = 100 * macro(r, "axial_strain", m)
        a1.plot(ea, macro(r, "q", m) / 1e3, color=f"C{i % 10}", label=labels[i])
        ev = macro(r, "volumetric_strain", m)
        if ev is not None:
            a2.plot(ea, 100 * ev, color=f"C{i % 10}", label=labels[i])
    a1.set_ylabel("deviator stress q (kPa)")
    a2.set_ylabel("volumetric strain (%, compression +)")
    a2.set_xlabel("axial strain (%)")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    a1.legend(fontsize=8)
    _save(fig, out, "q_volumetric_strain.png", written)


def plot_vs_strain(runs, labels, masks, out, written, notes, column, ylabel, name,
                   scale=1.0, logy=False, hline=None):
    idx = _have(runs, "macro", "axial_strain", column)
    if not idx:
        return notes.append(f"{name}: no file has macro {column}")
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for i in idx:
        r, m = runs[i], masks[i]
        ax.plot(100 * macro(r, "axial_strain", m), scale * macro(r, column, m),
                color=f"C{i % 10}", label=labels[i])
    if hline is not None:
        ax.axhline(hline[0], color="k", ls=":", lw=1, label=hline[1])
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _save(fig, out, name, written)


def plot_phi_b(summaries, out, written, notes):
    pts = [(s["b_mean"], s["max_phi_deg"], s["label"]) for s in summaries
           if "b_mean" in s and "max_phi_deg" in s]
    if not pts:
        return notes.append("phi_max_vs_b.png: no file has macro sin_phi and b (or sigma_1..3)")
    pts.sort()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color="C0")
    for b, phi, lab in pts:
        ax.annotate(lab, (b, phi), textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.set_xlabel("b (mean over the shear)")
    ax.set_ylabel("max friction angle phi' (deg)")
    ax.set_xlim(min(-0.05, pts[0][0] - 0.05), max(1.05, pts[-1][0] + 0.05))
    ax.grid(alpha=0.3)
    _save(fig, out, "phi_max_vs_b.png", written)


def plot_p_u(runs, labels, masks, out, written, notes):
    have_p = _have(runs, "macro", "axial_strain", "p_eff")
    have_u = _have(runs, "macro", "axial_strain", "u")
    if not have_p and not have_u:
        return notes.append("p_u.png: no file has macro p_eff or u")
    panels = [(c, ix, lab) for c, ix, lab in
              (("p_eff", have_p, "mean effective stress p' (kPa)"),
               ("u", have_u, "excess pore pressure u (kPa)")) if ix]
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 4 * len(panels)), sharex=True, squeeze=False)
    for ax, (c, ix, lab) in zip(axes[:, 0], panels):
        for i in ix:
            r, m = runs[i], masks[i]
            ax.plot(100 * macro(r, "axial_strain", m), macro(r, c, m) / 1e3,
                    color=f"C{i % 10}", label=labels[i])
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("axial strain (%)")
    _save(fig, out, "p_u.png", written)


def plot_stress_path(runs, labels, masks, out, written, notes):
    idx = _have(runs, "macro", "p_eff", "q")
    if not idx:
        return notes.append("stress_path.png: no file has macro p_eff and q")
    fig, ax = plt.subplots(figsize=(6.5, 5))
    for i in idx:
        r, m = runs[i], masks[i]
        ax.plot(macro(r, "p_eff", m) / 1e3, macro(r, "q", m) / 1e3, color=f"C{i % 10}",
                label=labels[i])
    ax.set_xlabel("mean effective stress p' (kPa)")
    ax.set_ylabel("deviator stress q (kPa)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=min(0, ax.get_ylim()[0]))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _save(fig, out, "stress_path.png", written)


def plot_fabric(runs, labels, out, written, notes):
    cols = [("a_r_d", "fabric $a^r_d$"), ("a_n_d", "normal force $a^n_d$"),
            ("a_t_d", "tangential force $a^t_d$")]
    idx = [i for i in range(len(runs)) if runs[i].col("fabric", "axial_strain") is not None
           and any(runs[i].col("fabric", c) is not None for c, _ in cols)]
    if not idx:
        return notes.append("fabric_ad.png: no file has /series/fabric")
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), sharex=True)
    for ax, (c, title) in zip(axes, cols):
        for i in idx:
            v = runs[i].col("fabric", c)
            if v is not None:
                ax.plot(100 * runs[i].col("fabric", "axial_strain"), v, color=f"C{i % 10}",
                        label=labels[i])
        ax.set_title(title)
        ax.set_xlabel("axial strain (%)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("deviatoric coefficient $a_d$")
    axes[0].legend(fontsize=8)
    _save(fig, out, "fabric_ad.png", written)


def plot_sff(runs, labels, out, written, notes):
    idx = _have(runs, "sff", "axial_strain", "sin_phi_lw", "sin_phi_sff")
    if not idx:
        return notes.append("sff.png: no file has /series/sff")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 8), sharex=True)
    for i in idx:
        r = runs[i]
        ea = 100 * r.col("sff", "axial_strain")
        lw, sff = r.col("sff", "sin_phi_lw"), r.col("sff", "sin_phi_sff")
        a1.plot(ea, lw, color=f"C{i % 10}", label=f"{labels[i]} Love-Weber")
        a1.plot(ea, sff, color=f"C{i % 10}", ls="--", label=f"{labels[i]} SFF")
        with np.errstate(invalid="ignore", divide="ignore"):
            a2.plot(ea, 100 * (sff - lw) / np.abs(lw), color=f"C{i % 10}", label=labels[i])
    for lim in (-10, 10):
        a2.axhline(lim, color="k", ls=":", lw=1)
    a1.set_ylabel("sin(phi')")
    a2.set_ylabel("(SFF - LW) / LW (%)")
    a2.set_xlabel("axial strain (%)")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    a1.legend(fontsize=7)
    _save(fig, out, "sff.png", written)


def strong_weak_column(run, net, k):
    """Principal value k (1..3) of the strong or weak fabric: sink/strong_weak_fabric
    writes R_s_k / R_w_k; strong_Rk / weak_Rk are accepted too."""
    for name in (f"R_{net[0]}_{k}", f"{net}_R{k}"):
        v = run.col("strong_weak", name)
        if v is not None:
            return v
    return None


def plot_strong_weak(runs, labels, out, written, notes):
    idx = [i for i in range(len(runs)) if runs[i].col("strong_weak", "axial_strain") is not None
           and any(strong_weak_column(runs[i], n, k) is not None
                   for n in ("strong", "weak") for k in (1, 2, 3))]
    if not idx:
        return notes.append("strong_weak.png: no file has /series/strong_weak")
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    styles = {1: "-", 2: "--", 3: ":"}
    for ax, net in zip(axes, ("strong", "weak")):
        for i in idx:
            ea = 100 * runs[i].col("strong_weak", "axial_strain")
            for k, ls in styles.items():
                v = strong_weak_column(runs[i], net, k)
                if v is not None:
                    ax.plot(ea, v, color=f"C{i % 10}", ls=ls, label=f"{labels[i]} R{k}")
        ax.set_title(f"{net} network: principal fabric")
        ax.set_xlabel("axial strain (%)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("principal value of R")
    axes[0].legend(fontsize=7)
    _save(fig, out, "strong_weak.png", written)


def polar_surface(h):
    """Bin-centre grid of an 18 (polar) x 36 (azimuthal) histogram, closed over the poles
    and the azimuth seam. Returns x, y, z with the polar axis (direction 1) vertical."""
    n_t, n_p = h.shape
    v = np.nan_to_num(np.clip(h, 0, None))
    th = (np.arange(n_t) + 0.5) * np.pi / n_t
    ph = (np.arange(n_p + 1) + 0.5) * 2 * np.pi / n_p
    v = np.hstack([v, v[:, :1]])
    th = np.concatenate([[0.0], th, [np.pi]])
    v = np.vstack([np.full(n_p + 1, v[0, :-1].mean()), v, np.full(n_p + 1, v[-1, :-1].mean())])
    T, P = np.meshgrid(th, ph, indexing="ij")
    n1, n2, n3 = np.cos(T), np.cos(P) * np.sin(T), np.sin(P) * np.sin(T)
    return v * n2, v * n3, v * n1, v


def plot_force_chains(runs, labels, out, written, notes):
    """The strong network (fn >= mean fn) of each run's last snapshot in two planes, the
    paper's Fig. 19: sigma_1 = Z vertical, sigma_2 = X and sigma_3 = Y horizontal. Each
    panel shows the contacts of a central slab 3 mean diameters thick; line width ~ fn."""
    from matplotlib.collections import LineCollection
    any_done = False
    for i, r in enumerate(runs):
        c = r.chains
        if c is None or len(c["fn"]) == 0:
            continue
        x, nodes, fn = c["x"], c["nodes"], c["fn"]
        strong = fn >= fn.mean()
        a, b = x[nodes[strong, 0]], x[nodes[strong, 1]]
        w = fn[strong] / fn.mean()
        slab = 3 * 2 * c["radius"].mean()
        fig, axes = plt.subplots(1, 2, figsize=(10, 5.2))
        for ax, (h, depth, hname) in zip(axes, ((0, 1, "X (sigma_2)"), (1, 0, "Y (sigma_3)"))):
            mid = 0.5 * (x[:, depth].min() + x[:, depth].max())
            keep = (np.abs(a[:, depth] - mid) < slab / 2) & (np.abs(b[:, depth] - mid) < slab / 2)
            seg = np.stack([a[keep][:, [h, 2]], b[keep][:, [h, 2]]], axis=1) * 1e3
            ax.add_collection(LineCollection(seg, linewidths=0.6 * w[keep], colors="k"))
            ax.set_xlim(1e3 * x[:, h].min(), 1e3 * x[:, h].max())
            ax.set_ylim(1e3 * x[:, 2].min(), 1e3 * x[:, 2].max())
            ax.set_aspect("equal")
            ax.set_xlabel(f"{hname} (mm)")
            ax.set_ylabel("Z (sigma_1) (mm)")
            ax.set_title(f"strong contacts in a {1e3 * slab:.1f} mm slab: {int(keep.sum())}")
        fig.suptitle(f"{labels[i]}: strong network at '{c['label']}'")
        _save(fig, out, f"force_chains_{_slug(labels[i])}.png", written)
        any_done = True
    if not any_done:
        notes.append("force_chains_*.png: no file has a snapshot with contacts")


def plot_histograms(runs, labels, out, written, notes):
    if not any(r.histograms for r in runs):
        return notes.append("hist_*.png: no file has /histograms")
    for i, r in enumerate(runs):
        for state, h in sorted(r.histograms.items()):
            kinds = [(k, t) for k, t in HIST_KINDS if k in h]
            fig = plt.figure(figsize=(5 * len(kinds), 5))
            for n, (k, title) in enumerate(kinds, 1):
                ax = fig.add_subplot(1, len(kinds), n, projection="3d")
                x, y, z, v = polar_surface(h[k])
                vmax = v.max() if v.max() > 0 else 1.0
                ax.plot_surface(x, y, z, facecolors=cm.viridis(v / vmax), rstride=1, cstride=1,
                                linewidth=0, antialiased=False, shade=False)
                lim = float(np.abs(np.stack([x, y, z])).max()) or 1.0
                ax.set_xlim(-lim, lim), ax.set_ylim(-lim, lim), ax.set_zlim(-lim, lim)
                ax.set_box_aspect((1, 1, 1))
                ax.set_xlabel("2"), ax.set_ylabel("3"), ax.set_zlabel("1")
                ax.set_title(title, fontsize=9)
            strain = h["attrs"].get("axial_strain")
            extra = f", axial strain {100 * float(strain):.2f} %" if strain is not None else ""
            fig.suptitle(f"{labels[i]}: {state}{extra}")
            _save(fig, out, f"hist_{_slug(labels[i])}_{_slug(state)}.png", written)


def fluid_group(run):
    """The first /series/fluid_<id> of a run (a field solver's per-coupling row), or None."""
    for g in sorted(run.series):
        if g.startswith("fluid_") and "time" in run.series[g] and "u" in run.series[g]:
            return g
    return None


def plot_fluid(runs, labels, out, written, notes):
    idx = [i for i, r in enumerate(runs) if fluid_group(r)]
    if not idx:
        return notes.append("fluid.png: no file has a /series/fluid_<id> (a field solver's)")
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(7, 10), sharex=True)
    for i in idx:
        g = runs[i].series[fluid_group(runs[i])]
        t, c = 1e3 * g["time"], f"C{i % 10}"
        a1.plot(t, g["u"] / 1e3, color=c, label=f"{labels[i]}: u (pore-volume mean)")
        if "pore_pressure_spread" in g:
            a1.plot(t, g["pore_pressure_spread"] / 1e3, color=c, ls=":", label=f"{labels[i]}: spread (max - min)")
        if "pressure_iterations_1" in g:
            a2.plot(t, g["pressure_iterations_1"], color=c, lw=0.6, label=f"{labels[i]}: PISO pressure iterations, corrector 1")
        if "steps" in g:
            a2.plot(t, g["steps"], color=c, lw=0.6, label=f"{labels[i]}: CVODE steps")
        if all(k in g for k in ("wall_gather", "wall_solve", "wall_apply")):
            a3.plot(t, 1e3 * (g["wall_gather"] + g["wall_solve"] + g["wall_apply"]), color=c, lw=0.6,
                    label=f"{labels[i]}: fluid wall time")
    a1.set_ylabel("pore pressure (kPa)")
    a2.set_ylabel("solver work per coupling")
    a3.set_ylabel("wall time per coupling (ms)")
    a3.set_xlabel("time (ms)")
    for a in (a1, a2, a3):
        a.grid(alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=7)
    _save(fig, out, "fluid.png", written)


def _slug(s):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", str(s)).strip("_") or "run"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n", 2)[2])
    ap.add_argument("files", nargs="+", metavar="FILE", help="results.h5 files")
    ap.add_argument("--out", required=True, metavar="DIR", help="folder for the PNGs")
    ap.add_argument("--labels", metavar="a,b,...", help="one legend label per file")
    ap.add_argument("--all-stages", action="store_true",
                    help="macro curves over every stage, not only the last (the shear)")
    a = ap.parse_args(argv)
    try:
        for p in a.files:
            if not os.path.isfile(p):
                raise InputProblem(f"{p}: no such file")
        runs = [Run(p) for p in a.files]
        labels = labels_for(runs, a.labels)
    except InputProblem as e:
        print(f"grainlab_plot: error: {e}", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    masks = [shear_rows(r, a.all_stages) for r in runs]
    summaries = [summarize(r, l, m) if m is not None else {"label": l, "file": r.path}
                 for r, l, m in zip(runs, labels, masks)]
    written, notes = [], []
    plot_q_ev(runs, labels, masks, a.out, written, notes)
    plot_vs_strain(runs, labels, masks, a.out, written, notes, "sin_phi", "sin(phi')", "sin_phi.png")
    plot_phi_b(summaries, a.out, written, notes)
    plot_vs_strain(runs, labels, masks, a.out, written, notes, "I_uf",
                   "unbalanced force index $I_{uf}$", "I_uf.png", logy=True,
                   hline=(0.01, "quasi-static limit 0.01"))
    plot_p_u(runs, labels, masks, a.out, written, notes)
    plot_stress_path(runs, labels, masks, a.out, written, notes)
    plot_fabric(runs, labels, a.out, written, notes)
    plot_sff(runs, labels, a.out, written, notes)
    plot_strong_weak(runs, labels, a.out, written, notes)
    plot_histograms(runs, labels, a.out, written, notes)
    plot_force_chains(runs, labels, a.out, written, notes)
    plot_fluid(runs, labels, a.out, written, notes)
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summaries, f, indent=2)
    for n in notes:
        print(f"grainlab_plot: skipped {n}")
    for w in written:
        print(f"grainlab_plot: wrote {w}")
    return 0


def run_guarded(entry, prog, doing):
    """Exit with entry()'s code; Ctrl-C exits 130, any other failure says what and exits 1."""
    try:
        sys.exit(entry())
    except KeyboardInterrupt:
        sys.exit(130)
    except Exception as e:  # a plotting failure: say what, exit 1
        print(f"{prog}: error while {doing}: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    run_guarded(main, "grainlab_plot", "plotting")
