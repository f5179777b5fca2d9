#!/usr/bin/python3
"""The stability map: where each explicit part of a run fails, from the sweeps of
apps/experiments/stability_small_*.json run by `grainlab sweep`.

    grainlab sweep apps/experiments/stability_small_dem.json --out runs/stability_dem   (and piso, drag, cvode)
    apps/studies/stability_map.py runs/stability_dem runs/stability_piso runs/stability_drag runs/stability_cvode \
        --out docs/figures/speed-accuracy

Each variant is classified by what the run itself said:
  ran        exit 0, and (where the sweep names a reference) its u(t) within --tolerance of the
             reference's (RMS over the common time span, relative to the reference's max |u|)
  inaccurate exit 0 but u(t) off the reference by more than --tolerance: a failure no guard caught
  stopped    exit != 0: the message of the guard that stopped it (overlap explosion, non-finite
             state, a particle escaping, a solver failure)
and placed on the axis of its own limit:
  DEM    dt / Rayleigh step; against the central-difference limit 2/omega of the consolidated
         packing's normal Hertz springs (Gershgorin's bound over the whole packing, and one grain
         on its fixed neighbours)
  PISO   the largest acoustic Courant number dt c / h of the run's couplings (its own series)
  drag   the coupling interval / the shortest drag relaxation m/c of a grain (its own series);
         a lone grain under a held drag is stable below 2
  CVODE  the acoustic Courant number its interval would have had (CVODE has no such limit)
Writes stability_map.png and stability_map.json into --out.
"""
import argparse
import json
import math
import os
import sys

import h5py
import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SOUND = 1.0 / math.sqrt(4.4e-7)  # m/s, Table 1's C_f


def read_json(path):
    with open(path) as f:
        return json.load(f)


def variants(folder):
    """(manifest, [(variant, status or None, results path or None)])"""
    man = read_json(os.path.join(folder, "sweep.json"))
    out = []
    for v in man["variants"]:
        d = os.path.join(folder, v["folder"])
        st = os.path.join(d, "status.json")
        h5 = os.path.join(d, "results.h5")
        out.append((v, read_json(st) if os.path.exists(st) else None, h5 if os.path.exists(h5) else None))
    return man, out


def config(h5):
    with h5py.File(h5, "r") as f:
        return json.loads(f["meta"].attrs["config_json"])


def series(h5, group):
    with h5py.File(h5, "r") as f:
        if "series/" + group not in f:
            return {}
        g = f["series/" + group]
        return {k: g[k][...] for k in g}


def fluid_group(h5):
    with h5py.File(h5, "r") as f:
        return next((k for k in f.get("series", {}) if k.startswith("fluid_")), None)


def end_u(h5):
    m = series(h5, "macro")
    return float(m["u"][-1]) if "u" in m and len(m["u"]) else None


def u_history(h5):
    """(time, u) per coupling of a field solver, else per macro row."""
    g = fluid_group(h5)
    s = series(h5, g) if g else series(h5, "macro")
    return (s["time"], s["u"]) if "u" in s and len(s["u"]) > 1 else (None, None)


def u_error(h5, ref):
    """RMS of u(t) - u_ref(t) over the common time span, relative to max |u_ref|: an
    oscillating pressure is wrong all along even where its last value happens to be right."""
    t, u = u_history(h5)
    tr, ur = u_history(ref)
    if t is None or tr is None:
        return None
    lo, hi = max(t[0], tr[0]), min(t[-1], tr[-1])
    if not hi > lo:
        return None
    grid = np.linspace(lo, hi, 400)
    d = np.interp(grid, t, u) - np.interp(grid, tr, ur)
    return float(np.sqrt(np.mean(d * d)) / np.max(np.abs(ur)))


def dem_bounds(shared_h5):
    """2/omega over the contacts of the consolidated packing (the snapshot at the end of the
    stage before the shear), in units of the Rayleigh step of the
    smallest grain (normal Hertz springs only, undamped: tangential springs, rolling and
    damping shift the real limit)."""
    cfg = config(shared_h5)
    mat = next(iter(cfg["materials"].values()))
    E, nu, rho = mat["E"], mat["nu"], mat["density"]
    G = E / (2 * (1 + nu))
    with h5py.File(shared_h5, "r") as f:
        snaps = sorted(f["snapshots"])
        labels = [f["snapshots"][k].attrs.get("label", "") for k in snaps]
        s = f["snapshots"][snaps[labels.index("consolidate")] if "consolidate" in labels else snaps[-1]]
        x, r, nodes = s["position"][...], s["radius"][...], s["contacts/nodes"][...]
    m = rho * 4.0 / 3.0 * math.pi * r ** 3
    i, j = nodes[:, 0], nodes[:, 1]
    delta = r[i] + r[j] - np.linalg.norm(x[i] - x[j], axis=1)
    Rs = r[i] * r[j] / (r[i] + r[j])
    kn = 2 * E / (2 * (1 - nu ** 2)) * np.sqrt(Rs * np.clip(delta, 0, None))  # dF/d delta of Hertz
    K = np.zeros(len(r))
    np.add.at(K, i, kn)
    np.add.at(K, j, kn)
    off = np.zeros(len(r))
    w = kn / np.sqrt(m[i] * m[j])
    np.add.at(off, i, w)
    np.add.at(off, j, w)
    rayleigh = math.pi * r.min() * math.sqrt(rho / G) / (0.1631 * nu + 0.8766)
    one_grain = 2 / math.sqrt(np.max(K / m))            # a grain on fixed neighbours
    gershgorin = 2 / math.sqrt(np.max(K / m + off))     # a lower bound for the whole packing
    return {"rayleigh": rayleigh, "gershgorin": gershgorin / rayleigh, "one_grain": one_grain / rayleigh}


def kind_of(man):
    name = man.get("name", "")
    for k in ("dem", "piso", "drag", "cvode"):
        if name.endswith(k):
            return k
    raise SystemExit(f"{man.get('name')}: not a stability sweep (name ending in dem, piso, drag or cvode)")


def cell_size(h5):
    """The smallest cell side of the last snapshot's fluid mesh (m)."""
    with h5py.File(h5, "r") as f:
        for k in sorted(f.get("snapshots", {}), reverse=True):
            g = f["snapshots"][k]
            if "fluid" in g:
                return min(float(np.min(np.diff(g["fluid"][a][...]))) for a in ("nodes_x", "nodes_y", "nodes_z"))
    return None


def position(kind, h5):
    """The variant's place on its limit's axis, from the run's own records (None if it has none)."""
    if kind == "dem":
        return config(h5)["dem"]["dt_fraction"]
    g = fluid_group(h5)
    s = series(h5, g) if g else {}
    if len(s.get("time", [])) < 2:
        return None
    interval = float(np.median(np.diff(s["time"])))
    if kind == "piso":
        return float(np.max(s["acoustic_courant"]))
    if kind == "drag":
        return interval / float(np.min(s["drag_relaxation"]))
    h = cell_size(h5)
    return interval * SOUND / h if h else None


def classify(folder, tolerance):
    man, vs = variants(folder)
    kind = kind_of(man)
    ref_label = None
    if man.get("reference"):
        ref_label = man["reference"] if isinstance(man["reference"], str) else None
    ref = next(((v, st, h5) for v, st, h5 in vs if v["label"] == ref_label), None) if ref_label else None
    ref_h5 = ref[2] if ref and ref[2] and ref[1] and ref[1].get("exit_code") == 0 else None
    rows = []
    for v, st, h5 in vs:
        row = {"label": v["label"], "state": "missing", "x": None, "message": None}
        if st is None:
            rows.append(row)
            continue
        row["exit_code"] = st.get("exit_code")
        row["message"] = st.get("message")
        if h5:
            try:
                row["x"] = position(kind, h5)
            except (OSError, KeyError, StopIteration):
                row["x"] = None
        if row["x"] is None:
            row["x"] = axis_value(kind, v, folder)
        if st.get("exit_code") != 0:
            row["state"] = "stopped"
        else:
            row["u_end"] = end_u(h5) if h5 else None
            err = u_error(h5, ref_h5) if h5 and ref_h5 else None
            row["u_error"] = err
            row["state"] = "inaccurate" if err is not None and err > tolerance else "ran"
        rows.append(row)
    return man, kind, rows


def axis_value(kind, v, folder):
    """A run stopped before its records: the swept value itself where it is the axis (DEM)."""
    doc = read_json(os.path.join(folder, v["folder"], "experiment.json"))
    return doc["dem"].get("dt_fraction") if kind == "dem" else None


MARK = {"ran": ("o", "tab:green"), "inaccurate": ("^", "tab:orange"), "stopped": ("x", "tab:red"),
        "missing": (".", "0.6")}
TITLE = {"dem": "DEM step / Rayleigh step", "piso": "PISO: acoustic Courant number dt c / h",
         "drag": "coupling interval / drag relaxation m/c", "cvode": "CVODE: acoustic Courant number of its interval"}


def guard_word(msg):
    if not msg:
        return ""
    for key, word in (("overlap explosion", "overlap"), ("non-finite", "non-finite"), ("left the domain", "escape"),
                      ("CV_", "CVODE"), ("did not converge", "solver"), ("above the fluid's limit", "guard")):
        if key in msg:
            return word
    return "failed"


def draw(maps, bounds, out):
    fig, axes = plt.subplots(len(maps), 1, figsize=(8, 2.1 * len(maps) + 0.6), squeeze=False)
    for ax, (kind, rows) in zip(axes[:, 0], maps):
        last_note = None
        for r in sorted(rows, key=lambda r: r["x"] if r["x"] is not None else 0):
            if r["x"] is None:
                continue
            mk, col = MARK[r["state"]]
            ax.scatter([r["x"]], [0], marker=mk, s=70, color=col, zorder=3)
            note = guard_word(r.get("message")) if r["state"] == "stopped" else (
                f"{100 * r['u_error']:.0f} %" if r.get("u_error") is not None else "")
            if note != last_note:  # a run of equal verdicts is labelled once, at its start
                ax.annotate(note, (r["x"], 0), textcoords="offset points", xytext=(0, 9), ha="center", fontsize=7)
            last_note = note
        if kind == "dem" and bounds:
            ax.axvline(bounds["gershgorin"], color="k", ls="--", lw=1)
            ax.axvline(bounds["one_grain"], color="k", ls=":", lw=1)
            ax.text(bounds["gershgorin"], -0.8, " 2/omega (Gershgorin)", fontsize=7, rotation=0)
            ax.text(bounds["one_grain"], -0.55, " 2/omega (one grain)", fontsize=7)
        if kind in ("piso", "cvode"):
            ax.axvline(1.0, color="k", ls="--", lw=1)
            ax.text(1.0, -0.8, " acoustic CFL 1", fontsize=7)
        if kind == "drag":
            ax.axvline(2.0, color="k", ls="--", lw=1)
            ax.text(2.0, -0.8, " lone grain: 2 m/c", fontsize=7)
        ax.set_xscale("log")
        ax.set_ylim(-1, 1)
        ax.set_yticks([])
        ax.set_title(TITLE[kind], fontsize=9)
    handles = [plt.Line2D([], [], marker=MARK[k][0], color=MARK[k][1], ls="") for k in ("ran", "inaccurate", "stopped")]
    fig.legend(handles, ["ran (u vs reference)", "ran, u off by > tolerance (no guard caught it)",
                         "stopped by a run guard"], loc="lower center", ncol=3, fontsize=8)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweeps", nargs="+", help="output folders of the stability sweeps")
    ap.add_argument("--out", required=True, help="folder for stability_map.png and .json")
    ap.add_argument("--tolerance", type=float, default=0.05, help="relative u error that counts as a failure")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    maps, bounds, report = [], None, {}
    for folder in a.sweeps:
        man, kind, rows = classify(folder, a.tolerance)
        maps.append((kind, rows))
        report[kind] = rows
        # the DEM's bounds from the consolidated packing: the shared stages' run, else the
        # variant with the smallest step that ran
        ran = [r for r in rows if r["state"] == "ran" and r["x"] is not None]
        shared = os.path.join(folder, "shared", "results.h5")
        if kind == "dem" and (ran or os.path.exists(shared)):
            if not os.path.exists(shared):
                first = min(ran, key=lambda r: r["x"])
                v = next(v for v in read_json(os.path.join(folder, "sweep.json"))["variants"]
                         if v["label"] == first["label"])
                shared = os.path.join(folder, v["folder"], "results.h5")
            bounds = dem_bounds(shared)
            report["dem_bounds"] = bounds
    order = {"dem": 0, "piso": 1, "drag": 2, "cvode": 3}
    maps.sort(key=lambda m: order[m[0]])
    draw(maps, bounds, os.path.join(a.out, "stability_map.png"))
    with open(os.path.join(a.out, "stability_map.json"), "w") as f:
        json.dump(report, f, indent=1)
    for kind, rows in maps:
        print(kind)
        for r in rows:
            x = f"{r['x']:.3g}" if r["x"] is not None else "?"
            extra = f" u rms {100 * r['u_error']:.1f} %" if r.get("u_error") is not None else ""
            print(f"  {r['label']:<28} x = {x:<7} {r['state']:<10}{extra} {guard_word(r.get('message'))}")
    if bounds:
        print(f"DEM: 2/omega = {bounds['gershgorin']:.3g} (Gershgorin) - {bounds['one_grain']:.3g} (one grain) "
              f"x the Rayleigh step {bounds['rayleigh']:.4g} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
