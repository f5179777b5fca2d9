"""ParaView's own XDMF 3 reader opens snapshots.xdmf (written by Hdf5Recorder through
make_synthetic_results: two snapshots of a 27-sphere lattice with 54 touching contacts,
fn = 1 + lattice column) and sees particles as 27 vertices with their point data and
contacts as 54 two-node lines with fn as cell data. Run with pvpython:
    pvpython test_xdmf_paraview.py WRITER WORKDIR
"""
import os
import shutil
import subprocess
import sys

from paraview.simple import Xdmf3ReaderS, servermanager

writer, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
subprocess.run([writer, work, "xdmf_check", "0"], check=True)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


r = Xdmf3ReaderS(FileName=[os.path.join(work, "snapshots.xdmf")])
r.UpdatePipelineInformation()
times = list(r.TimestepValues)
check(times == [0.0, 0.01], f"time steps {times}")
# Xdmf Polyvertex/Polyline arrive as VTK poly-vertex/poly-line cells (or plain ones)
POINT_CELLS, LINE_CELLS = {1, 2}, {3, 4}
for t in times:
    r.UpdatePipeline(t)
    d = servermanager.Fetch(r)
    grids = []
    it = d.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        grids.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    check(len(grids) == 2, f"t={t}: {len(grids)} grids, expected particles and contacts")
    if len(grids) != 2:
        continue
    parts = [g for g in grids if g.GetPointData().GetArray("radius") is not None]
    lines = [g for g in grids if g.GetCellData().GetArray("fn") is not None]
    check(len(parts) == 1 and len(lines) == 1, f"t={t}: grids not told apart")
    if len(parts) != 1 or len(lines) != 1:
        continue
    p, c = parts[0], lines[0]
    check(p.GetNumberOfPoints() == 27 and p.GetNumberOfCells() == 27, f"t={t}: particle counts")
    check(all(p.GetCellType(k) in POINT_CELLS and p.GetCell(k).GetNumberOfPoints() == 1
              for k in range(27)), f"t={t}: particles not single-point cells")
    for a in ("velocity", "force_magnitude", "id"):
        check(p.GetPointData().GetArray(a) is not None, f"t={t}: no point array {a}")
    check(c.GetNumberOfCells() == 54, f"t={t}: {c.GetNumberOfCells()} contact lines, expected 54")
    check(all(c.GetCellType(k) in LINE_CELLS and c.GetCell(k).GetNumberOfPoints() == 2
              for k in range(c.GetNumberOfCells())), f"t={t}: contacts not 2-node lines")
    fn = c.GetCellData().GetArray("fn")
    vals = sorted(fn.GetValue(k) for k in range(fn.GetNumberOfTuples()))
    # 9 x-pairs per lattice column pair (a = 0, 1) plus 18 y/z pairs per column a = 0, 1, 2
    expect = sorted([1.0 + a for a in (0, 1) for _ in range(9)] +
                    [1.0 + a for a in (0, 1, 2) for _ in range(12)])
    check(vals == expect, f"t={t}: fn values {vals}")
    # a line joins two particle centres 1.9 apart
    pts = c.GetPoints()
    ids = c.GetCell(0).GetPointIds()
    a, b = pts.GetPoint(ids.GetId(0)), pts.GetPoint(ids.GetId(1))
    dist = sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5
    check(abs(dist - 1.9) < 1e-12, f"t={t}: first line length {dist}")

if failures:
    sys.exit(f"{len(failures)} ParaView check(s) failed")
print("ParaView reads snapshots.xdmf as expected")
