#!/usr/bin/env python3
"""Runs the bad-document corpus through the real grainlab and checks each exit code and message.

usage: run_corpus.py GRAINLAB [DIR]   (DIR: this folder)

manifest.tsv has one entry a line: file, command, exit, expected message (tab-separated).
The command is `validate` or `run` (then with a fresh --out), optionally with more
arguments (`validate --set /dem/dt=1e400`). {file} in the message stands for the path
grainlab was given; the message must appear on a stderr line starting "error: ", so it
names the file, and it must name a place: a JSON pointer or line:column. A file named
gen:NAME is generated here (documents too large to commit: 1e5-deep JSON, 30,000-deep XML).
good.json and good.xml, the base every committed entry alters in one place, must pass.
"""
import os
import re
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
grainlab = sys.argv[1]
folder = sys.argv[2] if len(sys.argv) > 2 else here
tmp = tempfile.mkdtemp(prefix="grainlab_bad_documents_")


def generated(name):
    kind, depth = name.rsplit("_", 1)
    n = int(depth)
    if kind == "json_objects_nested":
        text = '{"a":' * n + "1" + "}" * n
    elif kind == "json_arrays_nested":
        text = '{"experiment": ' + "[" * n + "]" * n + "}"
    elif kind == "json_until_any_nested":
        text = '{"stages": [{"name": "s", "until": ' + '{"any": [' * n + '{"steps": 1}' + "]}" * n + "}]}"
    elif kind == "xml_elements_nested":
        text = "<grainlab>" + "<a>" * n + "</a>" * n + "</grainlab>"
    elif kind == "xml_items_nested":
        text = "<grainlab><x>" + '<item type="array">' * n + "</item>" * n + "</x></grainlab>"
        text = text.replace("<x><item", '<x type="array"><item', 1)
    else:
        sys.exit(f"unknown generated document {name}")
    path = os.path.join(tmp, name.replace("gen:", "") + (".xml" if kind.startswith("xml") else ".json"))
    with open(path, "w") as f:
        f.write(text)
    return path


def run(path, command, k):
    args = command.split()
    cmd = [grainlab, args[0], path] + args[1:]
    if args[0] == "run":
        cmd += ["-q", "--out", os.path.join(tmp, f"out{k}")]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, capture_output=True, env=env, timeout=600)
    return p.returncode, p.stderr.decode("utf-8", "replace"), p.stdout.decode("utf-8", "replace")


failures = []
for base in ("good.json", "good.xml"):
    code, err, out = run(os.path.join(folder, base), "validate", 0)
    if code != 0:
        failures.append(f"{base}: the base document must be valid (exit {code}):\n{err}")
place = re.compile(r"(^|[ :])/[A-Za-z0-9_~.-]|:\d+:\d+|:\d+: |\(document\)")
entries = 0
with open(os.path.join(folder, "manifest.tsv"), encoding="utf-8") as m:
    for k, line in enumerate(m, 1):
        if not line.strip() or line.startswith("#"):
            continue
        fields = line.rstrip("\n").split("\t")
        if len(fields) != 4:
            failures.append(f"manifest.tsv:{k}: expected 4 tab-separated fields, got {len(fields)}")
            continue
        name, command, want_code, want = fields
        path = generated(name[4:]) if name.startswith("gen:") else os.path.join(folder, name)
        if not os.path.exists(path):
            failures.append(f"manifest.tsv:{k}: {name} does not exist")
            continue
        expect = want.replace("{file}", path)
        if not place.search(want.replace("{file}", "")):
            failures.append(f"manifest.tsv:{k}: {name}: the expected message names no place (a pointer, (document) or line:col)")
        entries += 1
        code, err, out = run(path, command, k)
        lines = [l[len("error: "):] for l in err.splitlines() if l.startswith("error: ")]
        ok_code = str(code) == want_code
        ok_msg = any(expect in l for l in lines)
        if not (ok_code and ok_msg):
            failures.append(f"{name} ({command}): expected exit {want_code} and an error line containing\n"
                            f"    {expect}\n  got exit {code}:\n    " + "\n    ".join(err.splitlines()[:6]))
        print(f"{'ok  ' if ok_code and ok_msg else 'FAIL'} {name} ({command}): exit {code}")
for f in failures:
    print("\n" + f)
print(f"\n{entries - len([f for f in failures if not f.startswith('manifest')])} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
