#!/usr/bin/python3
"""Compare grainlab runs: curves, cost, error against a reference, Pareto chart.

    grainlab_compare.py RESULTS... --out DIR [--reference LABEL_OR_PATH] [--labels a,b,...]

RESULTS are results.h5 files, run folders (holding results.h5) or sweep folders (holding
sweep.json; they expand to their variants). DIR receives index.html, its PNGs
(curve_q.png, curve_u.png, curve_p_eff.png, curve_sin_phi.png, curve_a_d.png, pareto.png)
and compare.json (every number of the page). docs/compare.md describes the labels, the
reference rule, the error measures and the cost columns.
Exit status: 0 done, 2 bad input (unreadable file, no reference, wrong --labels),
1 failure while plotting.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from grainlab_plot import InputProblem, run_guarded  # noqa: E402  (also checks numpy/matplotlib/h5py)
import compare_inputs as inputs  # noqa: E402
import compare_metrics as metrics  # noqa: E402
import compare_report as report_out  # noqa: E402


def load(a):
    """Variants (read, labelled) and the reference with the rule that chose it."""
    variants, manifests = inputs.expand(a.results)
    inputs.read_all(variants)
    inputs.set_explicit_labels(variants, a.labels)
    reference, rule = inputs.find_reference(variants, manifests, a.reference)
    inputs.set_diff_labels(variants, reference)
    return variants, reference, rule


def build_report(variants, reference, rule):
    """compare.json's content: every number the page shows."""
    rows = []
    for v in variants:
        in_errors = not v.failed() and v.has_curves()
        rows.append({"label": v.label, "label_source": v.label_source, "folder": v.folder,
                     "results": v.results, "changes": v.changes(),
                     "exit_code": v.exit_code(), "message": v.message(), "failed": v.failed(),
                     "has_curves": v.has_curves(), "in_errors": in_errors,
                     "reference": v is reference,
                     "cost": metrics.cost(v, metrics.last_stage(reference.run)),
                     "error": metrics.errors(v.run, reference.run) if in_errors else None})
    chart = [i for i, r in enumerate(rows) if r["in_errors"] and r["cost"]["wall_time"] is not None
             and (r["error"] or {}).get("err") is not None]
    points = [(rows[i]["cost"]["wall_time"], rows[i]["error"]["err"]) for i in chart]
    front = [chart[k] for k in metrics.pareto_front(points)]
    for i, r in enumerate(rows):
        r["pareto"] = i in front
    return {"reference": {"label": reference.label, "results": reference.results, "rule": rule},
            "grid": {"points": metrics.GRID_POINTS, "spacing": "even in axial strain",
                     "range": "the axial-strain range both shear curves cover"},
            "variants": rows,
            "pareto": {"cost": "wall_time (s)", "error": "err", "charted": chart, "front": front,
                       "front_labels": [rows[i]["label"] for i in front],
                       "left_out": [r["label"] for i, r in enumerate(rows) if i not in chart]}}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n", 2)[2])
    ap.add_argument("results", nargs="+", metavar="RESULTS",
                    help="results.h5 files, run folders or sweep folders")
    ap.add_argument("--out", required=True, metavar="DIR", help="folder for index.html and its PNGs")
    ap.add_argument("--reference", metavar="LABEL_OR_PATH",
                    help="the reference variant: a results.h5 or folder path, or a label")
    ap.add_argument("--labels", metavar="a,b,...", help="one label per variant, in order")
    a = ap.parse_args(argv)
    try:
        variants, reference, rule = load(a)
    except InputProblem as e:
        print(f"grainlab_compare: error: {e}", file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    report = build_report(variants, reference, rule)
    written, notes = [], []
    report_out.plot_curves(variants, reference, a.out, written, notes)
    charted = [(variants[i], report["variants"][i]["cost"]["wall_time"],
                report["variants"][i]["error"]["err"]) for i in report["pareto"]["charted"]]
    front_in_chart = [report["pareto"]["charted"].index(i) for i in report["pareto"]["front"]]
    report_out.plot_pareto(charted, front_in_chart, reference, a.out, written, notes)
    report["pngs"] = [os.path.basename(w) for w in written]
    report["notes"] = notes
    report_out.write_json(os.path.join(a.out, "compare.json"), report)
    report_out.write_html(os.path.join(a.out, "index.html"), report, variants, reference, written, notes)
    for n in notes:
        print(f"grainlab_compare: skipped {n}")
    print(f"grainlab_compare: reference {reference.label} ({rule})")
    print(f"grainlab_compare: wrote {os.path.join(a.out, 'index.html')}")
    return 0


if __name__ == "__main__":
    run_guarded(main, "grainlab_compare", "comparing")
