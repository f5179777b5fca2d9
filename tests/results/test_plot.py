#!/usr/bin/python3
"""grainlab_plot.py on synthetic results.h5 files written by Hdf5Recorder
(make_synthetic_results; its header states the closed-form curves checked here).

Checks: every expected PNG exists and is a non-trivial PNG; the summary numbers the plots
show match the formulas; missing groups are skipped with a note (exit 0); an unreadable
file and wrong --labels exit 2 with a message naming the problem.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("--plot", required=True)
ap.add_argument("--writer", required=True)
ap.add_argument("--work", required=True)
args = ap.parse_args()

shutil.rmtree(args.work, ignore_errors=True)
os.makedirs(args.work)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def plot(files, out, *extra):
    return run([sys.executable, args.plot, *files, "--out", out, *extra])


def png_ok(path):
    # a real image: PNG signature and more than an empty canvas's few hundred bytes
    if not os.path.isfile(path) or os.path.getsize(path) < 2000:
        return False
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n"


# Two full runs (b = 0 drained, b = 0.5 undrained, same experiment name) and one with
# macro only.
runs = {"b0": ("triax", "0", []), "b05": ("triax", "0.5", ["--undrained"]),
        "macro_only": ("small", "1", ["--macro-only"])}
files = {}
for d, (name, b, extra) in runs.items():
    rc, out, err = run([args.writer, os.path.join(args.work, d), name, b, *extra])
    check(rc == 0, f"writer for {d} exited {rc}: {err}")
    files[d] = os.path.join(args.work, d, "results.h5")

# --- all groups present ------------------------------------------------------------
out = os.path.join(args.work, "png_all")
rc, so, se = plot([files["b0"], files["b05"]], out)
check(rc == 0, f"plot exited {rc}: {se}")
expected = ["q_volumetric_strain.png", "sin_phi.png", "phi_max_vs_b.png", "I_uf.png", "p_u.png",
            "stress_path.png",
            "fabric_ad.png", "sff.png", "strong_weak.png", "fluid.png"]
# same experiment name twice: labels get the folder appended
expected += [f"hist_triax_{d}_{s}.png" for d in ("b0", "b05") for s in ("initial", "peak")]
for name in expected:
    check(png_ok(os.path.join(out, name)), f"{name} missing or empty")
check("skipped" not in so, f"nothing should be skipped with every group present: {so}")

summary = {s["label"]: s for s in json.load(open(os.path.join(out, "summary.json")))}
check(set(summary) == {"triax (b0)", "triax (b05)"}, f"labels {sorted(summary)}")
s_peak, sigma3 = 0.6, 160e3
for label, b in (("triax (b0)", 0.0), ("triax (b05)", 0.5)):
    s = summary.get(label, {})
    # sin(phi') is sampled at its exact peak: max phi' = asin(0.6) to round-off
    check(abs(s.get("max_phi_deg", -1) - math.degrees(math.asin(s_peak))) < 1e-9,
          f"{label} max_phi_deg {s.get('max_phi_deg')}")
    # the peak sits at eps_a = 0.05 after 0.001 of consolidation strain
    check(abs(s.get("axial_strain_at_max_phi", -1) - 0.051) < 1e-12,
          f"{label} axial_strain_at_max_phi {s.get('axial_strain_at_max_phi')}")
    # b carries a wobble of amplitude 0.01; the consolidation rows (b = 1) must be ignored
    check(abs(s.get("b_mean", -1) - b) <= 0.01, f"{label} b_mean {s.get('b_mean')} vs {b}")
    # q at the peak for sigma_2 = sigma_3 + b (sigma_1 - sigma_3): (s1 - s3) sqrt(1 - b + b^2);
    # the b wobble moves it by < 1 %
    s1 = sigma3 * (1 + s_peak) / (1 - s_peak)
    q_peak = (s1 - sigma3) * math.sqrt(1 - b + b * b)
    check(abs(s.get("peak_q", 0) / q_peak - 1) < 0.01, f"{label} peak_q {s.get('peak_q')} vs {q_peak}")
    # eps_v = 0.3 e - 4 e^2 at the last shear row, axial strain e = 0.001 + 0.2
    e = 0.201
    check(abs(s.get("final_volumetric_strain", 1) - (0.3 * e - 4 * e * e)) < 1e-12,
          f"{label} final_volumetric_strain {s.get('final_volumetric_strain')}")
    # SFF = 0.95 LW in the synthetic file: 5 % apart
    check(abs(s.get("max_sff_relative_difference", 0) - 0.05) < 1e-9,
          f"{label} max_sff_relative_difference {s.get('max_sff_relative_difference')}")

# --- explicit labels; a macro-only file: micro plots skipped, not failed -------------
out2 = os.path.join(args.work, "png_macro")
rc, so, se = plot([files["macro_only"]], out2, "--labels", "only")
check(rc == 0, f"macro-only plot exited {rc}: {se}")
for name in ("q_volumetric_strain.png", "sin_phi.png", "phi_max_vs_b.png", "I_uf.png"):
    check(png_ok(os.path.join(out2, name)), f"macro-only {name} missing")
for name in ("fabric_ad.png", "sff.png", "strong_weak.png", "fluid.png"):
    check(not os.path.exists(os.path.join(out2, name)), f"macro-only wrote {name}")
    check(f"skipped {name}" in so, f"no skip note for {name}: {so}")
check("skipped hist_" in so, "no skip note for histograms")

# --- bad input: exit 2 with the file named -----------------------------------------
bad = os.path.join(args.work, "not_hdf5.h5")
with open(bad, "w") as f:
    f.write("this is not an HDF5 file\n")
rc, so, se = plot([files["b0"], bad], os.path.join(args.work, "png_bad"))
check(rc == 2 and "not_hdf5.h5" in se, f"unreadable file: rc {rc}, stderr {se!r}")
rc, so, se = plot([os.path.join(args.work, "missing.h5")], os.path.join(args.work, "png_bad"))
check(rc == 2 and "missing.h5" in se, f"missing file: rc {rc}, stderr {se!r}")
rc, so, se = plot([files["b0"], files["b05"]], os.path.join(args.work, "png_bad"), "--labels", "one")
check(rc == 2 and "--labels" in se, f"wrong label count: rc {rc}, stderr {se!r}")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all plot checks passed")
