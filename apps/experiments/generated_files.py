"""Writes generated experiment files, or with --check says which differ from what would be
written (the ctest checks make_undrained.py and make_sweeps.py run this way)."""
import json
import os


def text(doc):
    return json.dumps(doc, indent=2) + "\n"


def write_or_check(folder, experiments, argv, generator):
    check = "--check" in argv
    stale = []
    for name, doc in experiments.items():
        path = os.path.join(folder, name)
        new = text(doc)
        old = open(path).read() if os.path.exists(path) else None
        if old == new:
            continue
        if check:
            stale.append(name)
        else:
            with open(path, "w") as f:
                f.write(new)
            print(f"wrote {name}")
    if stale:
        print(f"out of date (run apps/experiments/{generator}): " + ", ".join(stale))
        return 1
    return 0
