#!/bin/bash
# usage: out_of_tree.sh <build dir> <source dir>
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d /tmp/grainlab_packaging.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix

echo "== the documented example is the one tested"
/usr/bin/python3 - "$src" <<'PY'
import sys, pathlib
src = pathlib.Path(sys.argv[1])
doc = (src / "docs/writing-a-plugin.md").read_text()
for f in ["CMakeLists.txt", "stokes.cpp"]:
    text = (src / "tests/packaging/example_plugin" / f).read_text()
    if text not in doc:
        sys.exit(f"docs/writing-a-plugin.md does not contain tests/packaging/example_plugin/{f} verbatim")
PY

echo "== install into $prefix"
cmake --install "$build" --prefix "$prefix" > "$tmp/install.log"
test -x "$prefix/bin/grainlab"
test -f "$prefix/lib/cmake/grainlab/grainlabConfig.cmake"
test -f "$prefix/lib/libgrainlab_mesh.so"

echo "== the installed grainlab loads its own plugins, never the build tree's"
# (the build tree's plugin folder was compiled into the core library and searched first)
env -u GRAINLAB_PLUGIN_PATH "$prefix/bin/grainlab" plugins --json > "$tmp/installed.json"
/usr/bin/python3 - "$tmp/installed.json" "$prefix" <<'PY'
import json, os, sys
prefix = os.path.realpath(sys.argv[2])
libs = [os.path.realpath(p["library"]) for p in json.load(open(sys.argv[1]))]
assert libs, "the installed grainlab found no plugins"
outside = [l for l in libs if not l.startswith(prefix + "/")]
assert not outside, "the installed grainlab loaded plugins from outside its prefix: " + ", ".join(outside)
print(len(libs), "plugins, all from", prefix)
PY

echo "== build the example plugin out of tree"
cp -r "$src/tests/packaging/example_plugin" "$tmp/example"
cmake -S "$tmp/example" -B "$tmp/example-build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$tmp/configure.log"
cmake --build "$tmp/example-build" -j2 > "$tmp/build.log"
so=$tmp/example-build/libgrainlab_drag_stokes.so
test -f "$so"

echo "== the installed grainlab lists it"
GRAINLAB_PLUGIN_PATH="$tmp/example-build" "$prefix/bin/grainlab" plugins --json > "$tmp/plugins.json"
/usr/bin/python3 - "$tmp/plugins.json" "$so" <<'PY'
import json, sys, os
plugins = {p["name"]: p for p in json.load(open(sys.argv[1]))}
p = plugins.get("drag/stokes")
assert p, "drag/stokes not listed: " + ", ".join(plugins)
assert os.path.realpath(p["library"]) == os.path.realpath(sys.argv[2]), p["library"]
assert p["category"] == "drag" and p["params"][0]["name"] == "exponent", p
print("listed:", p["name"], p["version"], p["library"])
PY

echo "== a program linking grainlab::core loads and runs it"
cmake -S "$src/tests/packaging/consumer" -B "$tmp/consumer-build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$tmp/consumer-configure.log"
cmake --build "$tmp/consumer-build" -j2 > "$tmp/consumer-build.log"
"$tmp/consumer-build/check_stokes" "$tmp/example-build"

echo "== the package provides grainlab::mesh (headers, library, exported target)"
test -f "$prefix/include/grainlab/mesh/structured_mesh.hpp"
grep -q "grainlab::mesh" "$prefix/lib/cmake/grainlab/grainlabTargets.cmake"
# Installed plugins linking it (interior measurement users, through servo/_common) find the
# installed copy ($ORIGIN/../..), not the build tree's.
ldd "$prefix/lib/grainlab/plugins/libgrainlab_sink_macro_stress.so" > "$tmp/ldd.txt"  # (no pipe: grep -q
grep -q "libgrainlab_mesh.so.0 => $prefix/" "$tmp/ldd.txt"              #  would SIGPIPE ldd)
"$tmp/consumer-build/check_mesh"
echo "packaging: OK"
