"""grainlab compare, part 1: what is compared (docs/compare.md).

Expands the command line's RESULTS (results.h5 files, run folders, sweep folders) into
variants, names each variant by what it changed and picks the reference variant.
"""
import json
import math
import os

from grainlab_plot import InputProblem, Run

# Leaves of the resolved config that never name a variant: the run's name, its prose,
# and output locations.
IGNORED_TOP_KEYS = {"experiment", "description"}
OUTPUT_PATH_WORDS = ("path", "dir", "file", "folder")


class Variant:
    """One thing compared: a run (maybe failed, maybe without results.h5)."""

    def __init__(self, results, folder, manifest_entry=None):
        self.results = results            # path of results.h5 (may not exist)
        self.folder = folder              # its folder
        self.name = os.path.basename(os.path.normpath(folder))
        self.manifest_entry = manifest_entry or {}
        self.variant_json = _read_json(os.path.join(folder, "variant.json"))
        self.status = _read_json(os.path.join(folder, "status.json"))
        self.run = None                   # grainlab_plot.Run once read
        self.config = None                # /meta/config_json, parsed
        self.label = None
        self.label_source = None          # "--labels", "changes", "config diff", "folder"
        self.read_problem = None          # why a failed variant's results.h5 was not read

    # -- status -------------------------------------------------------------------
    def exit_code(self):
        code = (self.status or {}).get("exit_code")
        return int(code) if code is not None else 0

    def failed(self):
        return self.exit_code() != 0

    def message(self):
        return (self.status or {}).get("message") or ""

    def has_curves(self):
        return self.run is not None and bool(self.run.series.get("macro"))

    def changes(self):
        for src in (self.variant_json, self.manifest_entry):
            if src and isinstance(src.get("changes"), dict) and src["changes"]:
                return src["changes"]
        return None

    def given_label(self):
        """A label the sweep gave this variant (variant.json / sweep.json), if any."""
        for src in (self.variant_json, self.manifest_entry):
            if src and src.get("label"):
                return str(src["label"])
        return None


def _read_json(path):
    if not os.path.isfile(path):
        return None
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise InputProblem(f"{path}: not readable JSON ({e})") from e


# ------------------------------------------------------------------------ expansion

def expand(paths):
    """Variants for the RESULTS arguments, and the sweep manifests met on the way."""
    variants, manifests = [], []
    for p in paths:
        if os.path.isfile(p):
            variants.append(Variant(p, os.path.dirname(os.path.abspath(p))))
        elif os.path.isfile(os.path.join(p, "sweep.json")):
            manifest = _read_json(os.path.join(p, "sweep.json"))
            manifests.append((p, manifest))
            for entry in manifest.get("variants", []):
                folder = os.path.join(p, entry.get("folder", ""))
                variants.append(Variant(os.path.join(folder, "results.h5"), folder, entry))
        elif os.path.isdir(p):
            variants.append(Variant(os.path.join(p, "results.h5"), p))
        else:
            raise InputProblem(f"{p}: no such file or folder")
    if not variants:
        raise InputProblem("nothing to compare: the sweep folders list no variants")
    return variants, manifests


def read_all(variants):
    """Opens each results.h5. A missing file is an error unless the variant failed
    (a failed sweep variant may have none); an unreadable file is always an error."""
    for v in variants:
        if not os.path.isfile(v.results):
            if v.failed():
                continue
            raise InputProblem(f"{v.results}: no such file")
        try:
            v.run = Run(v.results)
        except InputProblem as e:
            if not v.failed():
                raise
            v.read_problem = str(e)  # a failed run's partial file: listed, not compared
            continue
        try:
            v.config = json.loads(v.run.meta.get("config_json", "null"))
        except (TypeError, ValueError):
            v.config = None


# ------------------------------------------------------------------------ labels

def set_explicit_labels(variants, given):
    """--labels, else the sweep's changes. Returns nothing; unlabelled ones stay None."""
    if given is not None:
        names = [s.strip() for s in given.split(",")]
        if len(names) != len(variants):
            raise InputProblem(f"--labels has {len(names)} names for {len(variants)} variants")
        for v, n in zip(variants, names):
            v.label, v.label_source = n, "--labels"
        return
    for v in variants:
        ch = v.changes()
        if ch:
            v.label = ",".join(f"{k}={val}" for k, val in ch.items())
            v.label_source = "changes"


def set_diff_labels(variants, reference):
    """Labels of the variants still unnamed: their config's differences from the
    reference's, else the folder name. Duplicates get the folder appended."""
    ref_cfg = reference.config if reference is not None else None
    for v in variants:
        if v.label is not None:
            continue
        diff = config_diff(ref_cfg, v.config) if (ref_cfg is not None and v.config is not None
                                                   and v is not reference) else []
        if diff:
            v.label, v.label_source = ",".join(diff), "config diff"
        else:
            v.label, v.label_source = v.name, "folder"
    seen = {}
    for v in variants:
        seen.setdefault(v.label, []).append(v)
    for same in seen.values():
        if len(same) > 1:
            for k, v in enumerate(same):
                v.label = f"{v.label} ({v.name})" if v.label != v.name else f"{v.label} #{k + 1}"


def _value_text(x):
    if x is _MISSING:
        return "-"
    if isinstance(x, str):
        return x
    return json.dumps(x, separators=(",", ":"))


_MISSING = object()


def _leaves(x, pointer=()):
    """(pointer tuple, value) of every leaf; arrays of scalars are one leaf."""
    if isinstance(x, dict):
        for k, v in x.items():
            yield from _leaves(v, pointer + (str(k),))
    elif isinstance(x, list) and any(isinstance(e, (dict, list)) for e in x):
        for i, v in enumerate(x):
            yield from _leaves(v, pointer + (str(i),))
    else:
        yield pointer, x


def _by_id(cfg):
    """The config with components and stages keyed by id / name instead of position,
    so that adding one component does not shift the others."""
    out = dict(cfg)
    if isinstance(cfg.get("components"), list):
        out["components"] = {c.get("id", str(i)): c for i, c in enumerate(cfg["components"])}
    if isinstance(cfg.get("stages"), list):
        out["stages"] = {s.get("name", str(i)): s for i, s in enumerate(cfg["stages"])}
    return out


def _ignored(pointer):
    if not pointer or pointer[0] in IGNORED_TOP_KEYS:
        return True
    return pointer[0] == "outputs" and any(w in pointer[-1].lower() for w in OUTPUT_PATH_WORDS)


def config_diff(ref_cfg, cfg):
    """Short names of the leaves where cfg differs from ref_cfg (docs/compare.md):
    a component's plugin -> "<id>=<plugin after />" (its params then go unsaid),
    a param -> "<id>.<param>=<value>", a component only here -> "+<id>=<plugin>",
    one only in the reference -> "-<id>", anything else -> "<last two tokens>=<value>"."""
    ref, var = _by_id(ref_cfg), _by_id(cfg)
    names = []
    names += _component_diff(ref.get("components", {}), var.get("components", {}))
    ref_leaves = {p: v for p, v in _leaves({k: v for k, v in ref.items() if k != "components"})}
    var_leaves = {p: v for p, v in _leaves({k: v for k, v in var.items() if k != "components"})}
    for p in list(var_leaves) + [p for p in ref_leaves if p not in var_leaves]:
        if _ignored(p):
            continue
        a, b = ref_leaves.get(p, _MISSING), var_leaves.get(p, _MISSING)
        if a != b:
            names.append(f"{'/'.join(p[-2:])}={_value_text(b)}")
    return names


def _short_plugin(name):
    return str(name).split("/")[-1]


def _component_diff(ref, var):
    names = []
    for cid, c in var.items():
        r = ref.get(cid)
        if r is None:
            names.append(f"+{cid}={_short_plugin(c.get('plugin'))}")
            continue
        if r.get("plugin") != c.get("plugin"):
            names.append(f"{cid}={_short_plugin(c.get('plugin'))}")
            continue
        rp, cp = r.get("params", {}) or {}, c.get("params", {}) or {}
        for k in list(cp) + [k for k in rp if k not in cp]:
            if rp.get(k, _MISSING) != cp.get(k, _MISSING):
                names.append(f"{cid}.{k}={_value_text(cp.get(k, _MISSING))}")
        rest_r = {k: v for k, v in r.items() if k not in ("params", "plugin", "id")}
        rest_c = {k: v for k, v in c.items() if k not in ("params", "plugin", "id")}
        lr, lc = dict(_leaves(rest_r)), dict(_leaves(rest_c))
        for p in list(lc) + [p for p in lr if p not in lc]:
            if lr.get(p, _MISSING) != lc.get(p, _MISSING):
                tail = "/".join(((cid,) + p)[-2:])
                names.append(f"{tail}={_value_text(lc.get(p, _MISSING))}")
    names += [f"-{cid}" for cid in ref if cid not in var]
    return names


# ------------------------------------------------------------------------ reference

def find_reference(variants, manifests, option):
    """(reference variant, how it was chosen). Order: --reference, the sweep manifest's
    reference, the finest variant by rule. Raises InputProblem when none resolves."""
    usable = [v for v in variants if not v.failed() and v.has_curves()]
    if option:
        v = _match(variants, option)
        if v is None:
            raise InputProblem(f"--reference {option}: matches no variant (give a results.h5 "
                               f"path, a run folder, or one of the labels {_names(variants)})")
        if v not in usable:
            raise InputProblem(f"--reference {option}: that variant "
                               f"{'failed' if v.failed() else 'has no curves'}")
        return v, f"--reference {option}"
    passed_over = ""
    for root, manifest in manifests:
        label = manifest.get("reference")
        if label:
            v = next((x for x in variants if x.given_label() == label or
                      (x.changes() and ",".join(f"{k}={val}" for k, val in x.changes().items()) == label)),
                     None)
            if v is not None and v in usable:
                return v, f"the sweep manifest's reference ({os.path.join(root, 'sweep.json')})"
            why = "is not among the variants" if v is None else \
                ("failed" if v.failed() else "has no curves")
            passed_over += f" (the sweep manifest's reference {label} {why})"
    ref, rule = finest(usable, variants)
    return ref, rule + passed_over


def _names(variants):
    return ", ".join(repr(n) for n in dict.fromkeys(
        x for v in variants for x in (v.label, v.given_label(), v.name) if x))


def _match(variants, option):
    if os.path.exists(option):
        real = os.path.realpath(option)
        for v in variants:
            if real in (os.path.realpath(v.results), os.path.realpath(v.folder)):
                return v
    for attr in (lambda v: v.label, lambda v: v.given_label(), lambda v: v.name):
        hits = [v for v in variants if attr(v) == option]
        if len(hits) == 1:
            return hits[0]
    return None


RULES = ("smallest time step (/dem/dt, else /dem/dt_fraction)", "most fluid cells",
         "smallest fluid coupling interval (every.steps)")


def fineness(cfg, use_dt):
    """Sort key of the reference rule: smaller is finer."""
    dem = (cfg or {}).get("dem", {}) or {}
    dt = dem.get("dt") if use_dt else dem.get("dt_fraction", 0.2)
    cells, every = 0, math.inf
    for c in (cfg or {}).get("components", []) or []:
        if not str(c.get("plugin", "")).startswith("fluid/"):
            continue
        cl = (c.get("params") or {}).get("cells")
        if isinstance(cl, list) and cl:
            cells = max(cells, math.prod(int(n) for n in cl))
        ev = c.get("every") or {}
        every = min(every, ev.get("steps", 1) if isinstance(ev, dict) else 1)
    return (float(dt) if dt is not None else math.inf, -cells, every)


def finest(usable, variants):
    if not usable:
        raise InputProblem("no reference: no variant finished with curves "
                           "(options: --reference LABEL_OR_PATH, a sweep manifest's reference)")
    use_dt = all(((v.config or {}).get("dem") or {}).get("dt") is not None for v in usable)
    keys = [fineness(v.config, use_dt) for v in usable]
    best = min(keys)
    tied = [v for v, k in zip(usable, keys) if k == best]
    if len(tied) > 1:
        raise InputProblem("no reference: the finest-by-rule variants tie ("
                           + ", ".join(t.label or t.name for t in tied)
                           + "); pass --reference LABEL_OR_PATH (or a sweep manifest's reference)")
    ref = tied[0]
    if len(usable) == 1:
        return ref, "the only variant with curves"
    # which rule decided: the first key in which the runner-up differs
    others = sorted(k for k in keys if k != best)
    second = others[0]
    rule = next(RULES[i] for i in range(3) if second[i] != best[i])
    if rule == RULES[0]:
        rule = "smallest /dem/dt" if use_dt else "smallest /dem/dt_fraction"
    return ref, f"finest by rule: {rule}"
