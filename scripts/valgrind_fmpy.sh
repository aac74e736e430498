#!/usr/bin/env bash
# valgrind memcheck over an FMPy run of the release FMU (target/fmu/VSHP.fmu):
# python/vshp/tools/valgrind_fmpy.py under `valgrind --tool=memcheck --leak-check=full`,
# with PYTHONMALLOC=malloc so that CPython's allocator does not hide the heap.
# CPython and numpy have their own valgrind noise, so only errors (and
# definite or indirect leaks) with a frame in VSHP.so count; the script fails
# if there is any. The XML report stays in target/robustness/.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
FMU=${FMU:-target/fmu/VSHP.fmu}
[ -f "$FMU" ] || { echo "$FMU missing: cargo build --release first" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "valgrind is not installed" >&2; exit 1; }
mkdir -p target/robustness
XML=target/robustness/valgrind-fmpy.xml
start=$(date +%s)
PYTHONMALLOC=malloc valgrind --tool=memcheck --leak-check=full \
    --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect \
    --num-callers=40 --xml=yes --xml-file="$XML" \
    "$PY" -m vshp.tools.valgrind_fmpy "$FMU"
echo "valgrind run: $(( $(date +%s) - start )) s"
"$PY" - "$XML" <<'PYEOF'
import sys
import xml.etree.ElementTree as ET

root = ET.parse(sys.argv[1]).getroot()
errors = root.findall("error")
ours = []
for e in errors:
    objs = [f.findtext("obj") or "" for f in e.iter("frame")]
    if any(o.endswith("VSHP.so") for o in objs):
        ours.append(e)
print(f"valgrind memcheck: {len(errors)} error records in all, {len(ours)} with a frame in VSHP.so")
for e in ours[:10]:
    what = e.findtext("what") or e.findtext("xwhat/text")
    fns = [f.findtext("fn") for f in e.iter("frame")][:8]
    print(" ", e.findtext("kind"), what, fns)
sys.exit(1 if ours else 0)
PYEOF
