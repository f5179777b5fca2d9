#!/usr/bin/python3
"""grainlab_compare.py on synthetic results.h5 files whose answers are known.

The files are written here with h5py in the layout of docs/results.md, including the
/series/stages group (one row per stage end). Every file has a consolidation stage
(stage_index 1, axial strain 0 -> 0.001, q = 0) and a shear stage (stage_index 2, axial
strain 0.001 -> 0.051 in 51 rows) with

    q = s * 2e6 (eps_a - 0.001)          (s = 1 for the reference, 1.1, 1.2, 1.3 scaled)
    u = 5e4 sin(pi (eps_a - 0.001) / 0.05)

so against the reference, over the common range [0.001, 0.051] on the 201-point grid:
err_peak_q = s - 1, err_u = 0 and, q being linear from 0 and exact under linear
interpolation, err_q = (s - 1) RMS(q_ref)/max q_ref = (s - 1) sqrt((2N - 1) / (6 (N - 1)))
with N = 201 (the mean of k^2, k = 0..N-1, over (N-1)^2). Identical curves give 0 exactly.

Checks: errors, labels (from a sweep's changes and from config diffs), the reference
rules, the Pareto front of a constructed set, the cost numbers from the stages rows and
the status.json fallback, failed variants listed but excluded, every PNG written and
referenced by index.html, and the exit-2 paths. With --grainlab, also `grainlab compare`.
"""
import argparse
import copy
import json
import math
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("--compare", required=True, help="apps/plot/grainlab_compare.py")
ap.add_argument("--work", required=True)
ap.add_argument("--grainlab", help="the grainlab executable (checks `grainlab compare`)")
args = ap.parse_args()
shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)

problems = []
N = 201
C_Q = math.sqrt((2 * N - 1) / (6 * (N - 1)))   # RMS / max of a line from 0 on the grid
PNGS = ["curve_q.png", "curve_u.png", "curve_p_eff.png", "curve_sin_phi.png", "curve_a_d.png",
        "pareto.png"]


def expect(ok, what):
    if not ok:
        problems.append(what)
        print("FAIL:", what)


def near(a, b, tol=1e-12):
    return a is not None and b is not None and abs(a - b) <= tol * max(1.0, abs(b))


def compare(*argv, exe=None):
    cmd = [exe, "compare"] if exe else [sys.executable, args.compare]
    p = subprocess.run(cmd + [str(x) for x in argv], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


# ------------------------------------------------------------------ synthetic files

BASE = {
    "experiment": "synthetic_compare", "description": "closed-form curves",
    "dem": {"dt_fraction": 0.1},
    "components": [
        {"id": "drag", "plugin": "drag/gidaspow"},
        {"id": "pore", "plugin": "fluid/piso_compressible", "every": {"steps": 5},
         "params": {"cells": [6, 6, 6], "wall_pressure": "mean"}, "uses": {"drag": "drag"}},
        {"id": "shear", "plugin": "servo/true_triaxial", "params": {"b": 0.5, "sigma3": 160e3}}],
    "stages": [{"name": "generate", "components": [], "until": {"steps": 0}},
               {"name": "consolidate", "components": [], "until": {"steps": 5000}},
               {"name": "shear", "components": ["drag", "pore", "shear"],
                "until": {"metric": "axial_strain", "above": 0.051}}],
    "outputs": {"checkpoint": True}}


def config(*edits):
    """BASE with edits (pointer tuple, value); a component is addressed by its id."""
    c = copy.deepcopy(BASE)
    for path, value in edits:
        node = c
        for key in path[:-1]:
            node = next(x for x in node if x.get("id") == key) if isinstance(node, list) else node[key]
        node[path[-1]] = value
    return c


def write_group(f, name, cols):
    g = f.require_group("series/" + name)
    g.attrs["columns"] = ",".join(cols)
    for k, v in cols.items():
        g[k] = np.asarray(v, dtype=float)


def write_run(folder, cfg, scale=1.0, macro=True, stages=None, rows_to=None, stretch=1.0):
    """results.h5 in folder. stages: {"wall": [3 values], ...} or None; rows_to: keep only
    the macro rows of axial strain <= rows_to (a run that died early); stretch: the shear
    rows' strain increments times this (the same line q(eps_a), sampled elsewhere)."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, "results.h5")
    with h5py.File(path, "w") as f:
        m = f.create_group("meta")
        m.attrs["layout_version"] = 1
        m.attrs["config_json"] = json.dumps(cfg)
        m.attrs["git_revision"] = "synthetic"
        if macro:
            ea = np.concatenate([np.linspace(0, 0.001, 11)[:-1], 0.001 + 0.001 * stretch * np.arange(51)])
            st = np.where(np.arange(len(ea)) < 10, 1.0, 2.0)
            shear = st == 2
            x = np.where(shear, ea - 0.001, 0.0)
            q = np.where(shear, scale * 2e6 * x, 0.0)
            u = np.where(shear, 5e4 * np.sin(math.pi * x / 0.05), 0.0)
            p = 160e3 + q / 3 - u
            keep = ea <= (rows_to if rows_to is not None else 1.0)
            cols = {"time": 1e-2 * ea, "stage_index": st, "axial_strain": ea, "q": q, "u": u,
                    "p_eff": p, "sin_phi": q / (2 * (160e3 - u) + q)}
            write_group(f, "macro", {k: v[keep] for k, v in cols.items()})
            fe = ea[shear][::2]
            write_group(f, "fabric", {"time": 1e-2 * fe, "axial_strain": fe,
                                      "a_r_d": 0.1 * (fe - 0.001) / 0.05, "a_n_d": 0.3 * scale * (fe - 0.001),
                                      "a_t_d": 0.05 + 0 * fe})
        if stages is not None:
            write_group(f, "stages", {
                "stage_index": [0, 1, 2], "step": [0, 5000, 15000], "stage_steps": [0, 5000, 10000],
                "time": [0, 5e-4, 1.5e-3], "particles": [1000] * 3, "contacts": [0, 4000, 4100],
                "wall_time": stages["wall"], "loop_time": [0, 25, 60], "fluid_time": [0, 0, 15],
                "peak_rss": [1e8, 2e8, 3e8], "threads": [2] * 3})
            # a field solver's per-coupling wall columns: 1 s in the consolidation (not
            # counted), 2000 shear couplings of 7.5 ms = 15 s
            steps = 5.0 * np.arange(1, 3001)
            in_shear = steps > 5000
            write_group(f, "fluid_pore", {
                "step": steps, "time": 1e-7 * steps, "u": 0 * steps,
                "wall_gather": np.where(in_shear, 1e-3, 0.0),
                "wall_solve": np.where(in_shear, 5e-3, 1e-3), "wall_apply": np.where(in_shear, 1.5e-3, 0.0)})
    return path


W = args.work
files = {
    "ref": write_run(f"{W}/ref", config(), stages={"wall": [1, 30, 69]}),
    "same": write_run(f"{W}/same", config((("components", "drag", "plugin"), "drag/ergun")),
                      stages={"wall": [1, 20, 29]}),
    "scaled": write_run(f"{W}/scaled", config((("dem", "dt_fraction"), 0.2),
                                              (("components", "pore", "params", "cells"), [4, 4, 4])),
                        scale=1.1, stages={"wall": [1, 4, 5]}),
    "scaled12": write_run(f"{W}/scaled12", config((("components", "shear", "params", "b"), 0.25)),
                          scale=1.2, stages={"wall": [1, 9, 10]}),
    "scaled13": write_run(f"{W}/scaled13", config((("experiment",), "renamed only")),
                          scale=1.3, stages={"wall": [1, 1, 3]}),
    "nomacro": write_run(f"{W}/nomacro", config((("components", "pore", "plugin"), "fluid/lumped_undrained")),
                         macro=False, stages={"wall": [1, 2, 3]}),
    # the shear samples 1e-6 further apart: its last one lies just beyond the reference's end
    "stretched": write_run(f"{W}/stretched", config(), stretch=1 + 1e-6),
    "every10": write_run(f"{W}/every10", config((("components", "pore", "every"), {"steps": 10})),
                         stages={"wall": [1, 2, 3]}),
}


def load(out):
    with open(os.path.join(out, "compare.json")) as f:
        rep = json.load(f)
    return rep, {v["label"]: v for v in rep["variants"]}


def check_page(out, what):
    html = open(os.path.join(out, "index.html")).read()
    srcs = set(re.findall(r"src='([^']+)'", html))
    for p in PNGS:
        path = os.path.join(out, p)
        expect(os.path.isfile(path) and open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
               and os.path.getsize(path) > 2000, f"{what}: {p} missing or empty")
        expect(p in srcs, f"{what}: index.html does not show {p}")
    expect(all(not s.startswith("/") and os.path.isfile(os.path.join(out, s)) for s in srcs),
           f"{what}: index.html links {srcs} not all relative files beside it")
    expect("<script" not in html, f"{what}: index.html has JavaScript")
    return html


# ------------------------------------------------------------------ the constructed set
out = f"{W}/cmp_set"
rc, so, se = compare(*(files[k] for k in ("ref", "same", "scaled", "scaled12", "scaled13", "nomacro")),
                     "--out", out, "--reference", files["ref"])
expect(rc == 0, f"compare exited {rc}: {se}")
rep, by = load(out)
html = check_page(out, "constructed set")
labels = [v["label"] for v in rep["variants"]]
want = ["ref", "drag=ergun", "pore.cells=[4,4,4],dem/dt_fraction=0.2", "shear.b=0.25", "scaled13",
        "pore=lumped_undrained"]
expect(labels == want, f"config-diff labels {labels} vs {want}")
expect(rep["reference"]["label"] == "ref" and rep["reference"]["rule"].startswith("--reference"),
       f"reference {rep['reference']}")
e_same = by["drag=ergun"]["error"]
expect(all(e_same.get(k) == 0.0 for k in ("err_q", "err_u", "err_peak_q", "err")),
       f"identical curves: errors {e_same} not exactly 0")
for label, s in (("pore.cells=[4,4,4],dem/dt_fraction=0.2", 1.1), ("shear.b=0.25", 1.2),
                 ("scaled13", 1.3)):
    e = by[label]["error"]
    expect(near(e.get("err_peak_q"), s - 1), f"{label}: err_peak_q {e.get('err_peak_q')} vs {s - 1}")
    expect(near(e.get("err_q"), (s - 1) * C_Q), f"{label}: err_q {e.get('err_q')} vs {(s - 1) * C_Q}")
    expect(near(e.get("err_u"), 0.0), f"{label}: err_u {e.get('err_u')}")
    expect(near(e.get("err"), s - 1), f"{label}: err {e.get('err')}")
    expect(near(e.get("strain_lo"), 0.001) and near(e.get("strain_hi"), 0.051),
           f"{label}: strain range {e.get('strain_lo')} .. {e.get('strain_hi')}")
# Pareto: (wall, err) = ref (100, 0), same (50, 0), scaled (10, 0.1), scaled12 (20, 0.2),
# scaled13 (5, 0.3): same dominates ref, scaled dominates scaled12.
front = rep["pareto"]["front_labels"]
expect(front == ["scaled13", "pore.cells=[4,4,4],dem/dt_fraction=0.2", "drag=ergun"],
       f"Pareto front {front}")
expect(rep["pareto"]["left_out"] == ["pore=lumped_undrained"], f"left out {rep['pareto']['left_out']}")
c = by["ref"]["cost"]
for k, v in (("wall_time", 100.0), ("time_per_step", 6e-3), ("time_per_particle_step", 6e-6),
             ("fluid_share", 0.25), ("fluid_wall_columns", 15.0), ("fluid_share_columns", 0.25),
             ("fluid_columns_over_fluid_time", 1.0),
             ("peak_rss", 3e8)):
    expect(near(c.get(k), v, 1e-9), f"ref cost {k} = {c.get(k)} vs {v}")
expect(c["source"] == "/series/stages", f"ref cost source {c['source']}")
nm = by["pore=lumped_undrained"]
expect(not nm["has_curves"] and nm["error"] is None and near(nm["cost"]["wall_time"], 6.0),
       f"no-macro variant: {nm}")
expect("no curves" in html, "index.html does not mark the no-curves variant")
expect("pore=lumped_undrained" in html and "scaled13" in html, "index.html misses labels")

# the same line sampled at other strains, one beyond the common range's end: the peaks
# are the interpolated curves' maxima over the range, equal (a peak over the samples
# inside alone would miss the end and be 2 % off)
rc, so, se = compare(files["ref"], files["stretched"], "--out", f"{W}/cmp_stretched", "--reference", files["ref"])
rep, by = load(f"{W}/cmp_stretched") if rc == 0 else ({}, {})
e = by.get("stretched", {}).get("error") or {}
expect(rc == 0 and e.get("err_peak_q", 1) < 1e-12 and e.get("err_q", 1) < 1e-12
       and near(e.get("strain_hi"), 0.051), f"stretched sampling: rc {rc} {se} {e}")

# ------------------------------------------------------------------ reference rules
rc, so, se = compare(files["ref"], files["scaled"], "--out", f"{W}/cmp_rule_dt")
rep, _ = load(f"{W}/cmp_rule_dt") if rc == 0 else ({"reference": {}}, {})
expect(rc == 0 and rep["reference"].get("results") == files["ref"]
       and "dt_fraction" in rep["reference"].get("rule", ""), f"dt rule: rc {rc} {se} {rep['reference']}")
rc, so, se = compare(files["every10"], files["ref"], files["scaled"], "--out", f"{W}/cmp_rule_every")
rep, by = load(f"{W}/cmp_rule_every") if rc == 0 else ({"reference": {}}, {})
expect(rc == 0 and rep["reference"].get("results") == files["ref"]
       and "interval" in rep["reference"].get("rule", ""), f"every rule: rc {rc} {se} {rep['reference']}")
expect("pore/every" not in " ".join(by) and "every/steps=10" in by, f"every10 label: {sorted(by)}")
expect("finest by rule" in open(f"{W}/cmp_rule_every/index.html").read(), "page does not state the rule")
# a reference by label (--labels), and an explicit label list
rc, so, se = compare(files["ref"], files["scaled"], "--out", f"{W}/cmp_labels", "--labels", "fine,coarse",
                     "--reference", "fine")
rep, by = load(f"{W}/cmp_labels") if rc == 0 else ({"reference": {}}, {})
expect(rc == 0 and sorted(by) == ["coarse", "fine"] and rep["reference"].get("label") == "fine",
       f"--labels/--reference by label: rc {rc} {se} {sorted(by)}")

# ------------------------------------------------------------------ a sweep folder
sw = f"{W}/sweep"
entries = [("fluid=lumped,dt=fine", {"fluid": "lumped", "dt": "fine"}, 0, ""),
           ("fluid=lumped,dt=coarse", {"fluid": "lumped", "dt": "coarse"}, 0, ""),
           ("fluid=piso,dt=fine", {"fluid": "piso", "dt": "fine"}, 1, "run failed: blow-up at step 42"),
           ("fluid=piso,dt=coarse", {"fluid": "piso", "dt": "coarse"}, 137, "killed by signal 9"),
           ("fluid=piso,dt=tiny", {"fluid": "piso", "dt": "tiny"}, 1, "run failed: disk full")]
manifest = {"name": "syn", "reference": "fluid=lumped,dt=fine", "variants": []}
for i, (label, changes, code, msg) in enumerate(entries):
    folder = f"v{i:02d}"
    manifest["variants"].append({"index": i, "label": label, "folder": folder, "changes": changes})
    os.makedirs(f"{sw}/{folder}")
    json.dump({"sweep": "syn", "index": i, "label": label, "changes": changes},
              open(f"{sw}/{folder}/variant.json", "w"))
    json.dump({"exit_code": code, "wall_seconds": [120, 12, 3, 1, 2][i], "max_rss_bytes": 5e8, "message": msg},
              open(f"{sw}/{folder}/status.json", "w"))
# the finest dt_fraction is the failed v02: the manifest's reference must win over the rule
write_run(f"{sw}/v00", config(), stages={"wall": [1, 30, 69]})
write_run(f"{sw}/v01", config((("dem", "dt_fraction"), 0.2)), scale=1.1)        # no stages group
write_run(f"{sw}/v02", config((("dem", "dt_fraction"), 0.05)), rows_to=0.0005)  # died consolidating
open(f"{sw}/v04/results.h5", "w").write("truncated\n")                      # unreadable, failed
json.dump(manifest, open(f"{sw}/sweep.json", "w"))
out = f"{W}/cmp_sweep"
rc, so, se = compare(sw, "--out", out)
expect(rc == 0, f"sweep compare exited {rc}: {se}")
if rc == 0:
    rep, by = load(out)
    html = check_page(out, "sweep")
    expect([v["label"] for v in rep["variants"]] == [e[0] for e in entries],
           f"labels from changes: {[v['label'] for v in rep['variants']]}")
    expect(all(v["label_source"] == "changes" for v in rep["variants"]), "label source not 'changes'")
    expect(rep["reference"]["label"] == "fluid=lumped,dt=fine" and "manifest" in rep["reference"]["rule"],
           f"sweep reference {rep['reference']}")
    v1 = by["fluid=lumped,dt=coarse"]
    expect(v1["cost"]["source"] == "status.json" and near(v1["cost"]["wall_time"], 12.0)
           and near(v1["cost"]["peak_rss"], 5e8) and v1["cost"]["time_per_step"] is None,
           f"status.json fallback cost {v1['cost']}")
    expect(near(v1["error"]["err_peak_q"], 0.1), f"sweep err_peak_q {v1['error']}")
    for label, code in (("fluid=piso,dt=fine", 1), ("fluid=piso,dt=coarse", 137), ("fluid=piso,dt=tiny", 1)):
        v = by[label]
        expect(v["failed"] and v["exit_code"] == code and not v["in_errors"] and not v["pareto"]
               and label in rep["pareto"]["left_out"], f"failed variant {label}: {v}")
    expect("blow-up at step 42" in html and "killed by signal 9" in html and html.count("FAILED") >= 3
           and "cannot read" in html,
           "index.html does not list the failed variants with their messages")
    expect("curves of fluid=piso,dt=fine: failed in stage_index 1" in html,
           "the failed variant that stopped consolidating is not noted as left out of the curves")
    expect(rep["pareto"]["front_labels"] == ["fluid=lumped,dt=coarse", "fluid=lumped,dt=fine"],
           f"sweep front {rep['pareto']['front_labels']}")

# ------------------------------------------------------------------ exit 2
bad = f"{W}/not_hdf5/results.h5"
os.makedirs(os.path.dirname(bad))
open(bad, "w").write("not HDF5\n")
rc, so, se = compare(files["ref"], bad, "--out", f"{W}/cmp_bad")
expect(rc == 2 and "not_hdf5" in se, f"unreadable file: rc {rc}, {se!r}")
rc, so, se = compare(files["ref"], f"{W}/missing.h5", "--out", f"{W}/cmp_bad")
expect(rc == 2 and "missing.h5" in se, f"missing file: rc {rc}, {se!r}")
rc, so, se = compare(files["ref"], files["scaled"], "--out", f"{W}/cmp_bad", "--reference", "nonesuch")
expect(rc == 2 and "nonesuch" in se and "--reference" in se, f"unknown reference: rc {rc}, {se!r}")
# ref and same tie on every rule (they differ in the drag only): no reference
rc, so, se = compare(files["ref"], files["same"], "--out", f"{W}/cmp_bad")
expect(rc == 2 and "--reference" in se and "manifest" in se, f"tied rule: rc {rc}, {se!r}")
rc, so, se = compare(files["nomacro"], "--out", f"{W}/cmp_bad")
expect(rc == 2 and "no reference" in se, f"nothing with curves: rc {rc}, {se!r}")
rc, so, se = compare(files["ref"], files["scaled"], "--out", f"{W}/cmp_bad", "--labels", "one")
expect(rc == 2 and "--labels" in se, f"wrong --labels count: rc {rc}, {se!r}")

# ------------------------------------------------------------------ grainlab compare
if args.grainlab:
    rc, so, se = compare(files["ref"], files["scaled"], "--out", f"{W}/cmp_cli", "--labels", "a,b",
                         "--reference", "a", exe=args.grainlab)
    expect(rc == 0 and os.path.isfile(f"{W}/cmp_cli/index.html"), f"grainlab compare: rc {rc} {se}")
    rc, so, se = compare(files["ref"], bad, "--out", f"{W}/cmp_cli_bad", exe=args.grainlab)
    expect(rc == 2 and "not_hdf5" in se, f"grainlab compare, bad file: rc {rc} {se!r}")

if problems:
    print(f"{len(problems)} check(s) failed")
    sys.exit(1)
print("all compare checks passed")
