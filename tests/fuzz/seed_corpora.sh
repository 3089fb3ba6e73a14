#!/usr/bin/env bash
# Seed corpora of the fuzz harnesses, collected from the bundled files into OUT/<harness>/ (small;
# never committed). Usage: tests/fuzz/seed_corpora.sh BUILD_DIR OUT [MBM_DIR]
# BUILD_DIR holds app/cosmos (it writes the run-file seed); MBM_DIR defaults to CMake's
# COSMOS_MBM_DIR default and is skipped when absent.
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "$1" && pwd)"
out="$2"
mbm="${3:-$src/../shared/benchmarks/mbm}"
mkdir -p "$out"/{world,urdf,mesh,octomap,run_file,mbm,identify_log}

cp "$src"/worlds/*.yaml "$out/world/"
# A world including part.yaml, given after the "#@part" line (fuzz_world.cpp); the part's URDF path
# rewritten relative to the scratch folder it is written to.
{
  sed 's|include: common/puma560.yaml|include: part.yaml|' "$src/worlds/puma_box.yaml"
  echo "#@part"
  sed 's|\.\./robots/|robots/|' "$src/worlds/common/puma560.yaml"
} >"$out/world/puma_box_part.yaml"

cp "$src"/worlds/robots/*.urdf "$out/urdf/"

# The first byte picks the format (fuzz_mesh.cpp, fuzz_octomap.cpp).
{ printf s; cat "$src/worlds/meshes/table.stl"; } >"$out/mesh/table.stl"
{ printf o; cat "$src/worlds/meshes/shelf.obj"; } >"$out/mesh/shelf.obj"
{ printf d; cat "$src/worlds/meshes/bin.dae"; } >"$out/mesh/bin.dae"
{ printf b; cat "$src/worlds/maps/room.bt"; } >"$out/octomap/room.bt"

# A run file of a 0.2 s run of a bundled world (written beside links to the folders of worlds/),
# its URDF path made absolute so that the harness finds it.
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
for d in "$src"/worlds/*/; do ln -s "$d" "$scratch/$(basename "$d")"; done
sed -e 's|duration: 10|duration: 0.2|' -e '/within: 10/d' "$src/worlds/puma_box.yaml" >"$scratch/short.yaml"
# (exit 1: the goal is not reached in 0.2 s; the run file is written all the same)
"$build/app/cosmos" run "$scratch/short.yaml" --out "$scratch/run.json" >/dev/null || [ $? -eq 1 ]
python3 - "$scratch/run.json" "$src/worlds/robots/puma560.urdf" "$out/run_file/puma_box.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
doc["robot"]["urdf"] = sys.argv[2]
json.dump(doc, open(sys.argv[3], "w"))
PY

# MotionBenchMaker files cut to their first two problems (the whole families are 0.4-0.6 MB).
if [ -d "$mbm" ]; then
  python3 - "$mbm" "$out/mbm" <<'PY'
import json, pathlib, sys
src, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
for f in sorted(src.glob("*.json")):
    doc = json.loads(f.read_text())
    if isinstance(doc.get("problems"), list):
        doc["problems"] = doc["problems"][:2]
        doc["count"] = len(doc["problems"])
    elif isinstance(doc.get("problems"), dict):
        doc["problems"] = dict(list(doc["problems"].items())[:2])
    (out / f.name).write_text(json.dumps(doc))
PY
fi

# An identification log of the planar 3R arm: t, q1..q3, tau1..tau3 at 1 kHz.
awk 'BEGIN { for (i = 0; i < 400; ++i) { t = i / 1000;
  printf "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", t, sin(3*t), sin(5*t), sin(7*t),
         2*cos(3*t), cos(5*t), 0.5*cos(7*t) } }' >"$out/identify_log/planar3.csv"
