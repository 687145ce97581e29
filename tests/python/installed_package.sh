#!/bin/bash
# The Python package as a user installs it: `cmake --install` this build
# into a scratch prefix, then, from outside the build tree and with only
# that prefix on PYTHONPATH, requires that
#   - `import curvature_atlas` loads the installed copy (its __file__ and the
#     compiled _core are under the prefix, not the build tree);
#   - examples/cell_and_section.py runs end to end (it asserts that the
#     module's cell, orbit and section agree bit for bit) and writes a
#     section.csv with a header and one row per crossing it reports;
#   - the README's Python session runs as printed (readme_session.py).
#
#   installed_package.sh BUILD_DIR WORK_DIR PYTHON SOURCE_DIR
set -euo pipefail
build=$1 work=$2 python=$3 source=$4
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
site=$(echo "$work"/prefix/lib/python3*/dist-packages)
[ -f "$site/curvature_atlas/__init__.py" ] || { echo "no package under $site"; exit 1; }
cd "$work"
export PYTHONPATH=$site
"$python" - "$site" "$build/python" <<'PY'
import os, sys
import curvature_atlas as ca
site, build = (os.path.realpath(p) for p in sys.argv[1:3])  # build: the build tree's copy
for f in (ca.__file__, ca._core.__file__):
    f = os.path.realpath(f)
    assert f.startswith(site + os.sep), f"{f} is not the installed copy under {site}"
    assert not f.startswith(build + os.sep), f"{f} is the build tree's copy"
print("imported", os.path.realpath(ca.__file__))
PY
"$python" "$source/examples/cell_and_section.py" "$work/example" | tee "$work/example.log"
crossings=$(sed -n 's/^section: \([0-9]*\) crossings.*/\1/p' "$work/example.log")
rows=$(($(wc -l <"$work/example/section.csv") - 1))
[ "$(head -c 7 "$work/example/section.csv")" = "sample," ] || { echo "section.csv has no header"; exit 1; }
[ -n "$crossings" ] && [ "$rows" -eq "$crossings" ] && [ "$rows" -gt 0 ] ||
  { echo "section.csv has $rows rows, the example reported '$crossings' crossings"; exit 1; }
"$python" "$source/tests/python/readme_session.py" "$source/README.md"
echo "installed package: import, example ($rows crossings) and README session ok"
