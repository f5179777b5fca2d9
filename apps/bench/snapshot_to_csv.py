#!/usr/bin/env python3
"""Writes a results.h5 snapshot as the bench's CSV (id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz).

    python3 apps/bench/snapshot_to_csv.py out/packing/results.h5 packing.csv [--snapshot NNNNN] [--density 2670]

Takes the last complete snapshot (its `contacts` attribute, written last, is there) unless
--snapshot names one. generator/csv_import reads the file back; apps/bench/make_data.py turns
it into LIGGGHTS' data file.
"""
import argparse
import sys

import h5py


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results")
    ap.add_argument("csv")
    ap.add_argument("--snapshot", help="5-digit snapshot name (default: the last complete one)")
    ap.add_argument("--density", type=float, default=2670.0, help="kg/m^3 written in every row")
    a = ap.parse_args()
    with h5py.File(a.results, "r") as f:
        names = sorted(n for n in f["snapshots"] if n.isdigit() and "contacts" in f["snapshots"][n].attrs)
        if not names:
            sys.exit(f"{a.results}: no complete snapshot")
        name = a.snapshot or names[-1]
        if name not in names:
            sys.exit(f"{a.results}: no complete snapshot {name} (have {names[0]}..{names[-1]})")
        g = f["snapshots"][name]
        ids, r = g["id"][:], g["radius"][:]
        x, v, w = g["position"][:], g["velocity"][:], g["omega"][:]
    order = ids.argsort()
    with open(a.csv, "w") as out:
        out.write("id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n")
        for k in order:
            vals = [*x[k], r[k], a.density, *v[k], *w[k]]
            out.write(f"{ids[k]}," + ",".join(f"{q:.12e}" if i != 4 else f"{q:g}" for i, q in enumerate(vals)) + "\n")
    print(f"{a.csv}: {len(order)} particles from /snapshots/{name}")


if __name__ == "__main__":
    main()
