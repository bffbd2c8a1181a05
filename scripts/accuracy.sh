#!/usr/bin/env bash
# Regenerates the tables of docs/accuracy.md from the real walks (../shared/data/tyrex): imports each walk
# (irbnav import-tyrex), runs `irbnav table` for fix latencies 0 and 2 s with exact and IRB-like
# (0.3 m, 1 deg) fixes at intervals of 1, 2 and 5 s, then again for the paper's method and eskf-ped with each
# stream's lag taken off (import-tyrex --stream-lags estimate), and formats the figures as Markdown. With --update-doc
# it rewrites the part of docs/accuracy.md between its "tables" markers; otherwise it prints the Markdown.
# Everything it writes goes to build/accuracy/.
#
# With --cv [quick|full] it runs the leave-one-phone-out cross-validation of eskf-ped's tuning on all 24 walks
# instead (scripts/accuracy_cv.py: imports every walk, runs the grid, chooses on two phones and scores on the
# third, then each carrying mode's constraints, the fixes' noise learning and the 95 % radius's two parameters; the quick grid, the default,
# takes about 40 min on two cores, full
# about an hour) and rewrites the part of docs/accuracy.md between its "cv" markers.
#
# With --by-fix-age it prints how eskf-ped's error grows between exact fixes every 5 s, on time, on the 24 walks
# (irbnav eval --by-fix-age 1 on each walk; the median over the walks of each second's 67 %: docs/accuracy.md,
# "What limits"; about a minute).
set -euo pipefail
cd "$(dirname "$0")/.."
update=0
cv=""
by_age=0
case "${1:-}" in
  --update-doc) update=1 ;;
  --cv) cv="${2:-quick}" ;;
  --by-fix-age) by_age=1 ;;
  "") ;;
  *) echo "usage: bash scripts/accuracy.sh [--update-doc | --cv [quick|full] | --by-fix-age]" >&2; exit 2 ;;
esac
data=../shared/data/tyrex
[ -d "$data" ] || { echo "accuracy.sh: $data not found (the shared recordings are beside the checkout)" >&2; exit 1; }
cmake --preset host-release > /dev/null
cmake --build --preset host-release --target irbnav > /dev/null
irbnav=build/host-release/tools/irbnav/irbnav
out=build/accuracy
mkdir -p "$out"
import_all() {
  for d in "$data"/ios/* "$data"/android/*; do
    n=$(basename "$d")
    [ -f "$data/qualisys/$n.mat" ] || continue
    [ -f "$out/walks/$n/truth.csv" ] || "$irbnav" import-tyrex "$d" "$data/qualisys/$n.mat" --out "$out/walks/$n" > /dev/null
  done
}
if [ "$by_age" = 1 ]; then
  import_all
  mkdir -p "$out/by-age"
  for w in "$out"/walks/*/; do
    n=$(basename "$w")
    "$irbnav" fixes --truth "$w/truth.csv" --interval 5 --latency 0 --out "$out/by-age/$n-fixes.csv" > /dev/null
    "$irbnav" replay --imu "$w/imu.csv" --fixes "$out/by-age/$n-fixes.csv" --method eskf-ped \
      --out "$out/by-age/$n.csv" --quiet > /dev/null
    # Measured after the third fix, as the tables are (--after-fixes 3): the first capture is at 0 s.
    "$irbnav" eval --truth "$w/truth.csv" --traj "$out/by-age/$n.csv" --after 10 --by-fix-age 1 --json \
      > "$out/by-age/$n.json"
  done
  /usr/bin/python3 - "$out"/by-age/*.json <<'PY'
import json, statistics, sys
bins = {}
for path in sys.argv[1:]:
    for b in json.load(open(path))["by_fix_age"]:
        bins.setdefault(b["from_s"], []).append(b["horizontal"]["p67_m"])
print(f"eskf-ped, exact fixes every 5 s on time, {len(sys.argv) - 1} walks: 2D 67 % by fix age, median over the walks")
print("| fix age | " + " | ".join(f"{a:g}-{a + 1:g} s" for a in sorted(bins)) + " |")
print("|---|" + "---:|" * len(bins))
print("| 2D 67 % | " + " | ".join(f"{statistics.median(bins[a]):.3f} m" for a in sorted(bins)) + " |")
PY
  exit 0
fi
if [ -n "$cv" ]; then
  import_all
  # The runs are cached by command line: a changed binary must not reuse the last one's.
  rm -rf "$out/cv/runs"
  /usr/bin/python3 scripts/accuracy_cv.py "$irbnav" "$out/walks" "$out/cv" --grid "$cv" > "$out/cv.md"
  /usr/bin/python3 - "$out/cv.md" docs/accuracy.md <<'PY'
import sys
tables = open(sys.argv[1]).read()
doc = open(sys.argv[2]).read()
begin, end = "<!-- cv:begin (scripts/accuracy.sh --cv) -->", "<!-- cv:end -->"
i, j = doc.index(begin) + len(begin), doc.index(end)
open(sys.argv[2], "w").write(doc[:i] + "\n" + tables + "\n" + doc[j:])
PY
  echo "accuracy.sh: docs/accuracy.md's cross-validation updated ($cv grid)"
  exit 0
fi
walks="ios/Thibaud_iPhone5_NoDist_Texting ios/Thibaud_iPhone5_NoDist_Swinging android/Thibaud_Nexus5_NoDist_Texting"
for w in $walks; do
  n=$(basename "$w")
  "$irbnav" import-tyrex "$data/$w" "$data/qualisys/$n.mat" --out "$out/$n" > /dev/null
  for lat in 0 2; do
    "$irbnav" table --imu "$out/$n/imu.csv" --truth "$out/$n/truth.csv" --latency "$lat" \
      --csv "$out/$n/exact-$lat.csv" > /dev/null
    "$irbnav" table --imu "$out/$n/imu.csv" --truth "$out/$n/truth.csv" --latency "$lat" --sigma-pos 0.3 \
      --sigma-att-deg 1 --seed 1 --csv "$out/$n/irb-$lat.csv" > /dev/null
  done
  # The same walk with each stream's lag behind the motion estimated and taken off (method-notes.md).
  "$irbnav" import-tyrex "$data/$w" "$data/qualisys/$n.mat" --out "$out/$n-lags" --stream-lags estimate > /dev/null
  "$irbnav" table --imu "$out/$n-lags/imu.csv" --truth "$out/$n-lags/truth.csv" --latency 0 \
    --methods table-4,eskf-ped --csv "$out/$n-lags/exact-0.csv" > /dev/null
  "$irbnav" table --imu "$out/$n-lags/imu.csv" --truth "$out/$n-lags/truth.csv" --latency 2 --sigma-pos 0.3 \
    --sigma-att-deg 1 --seed 1 --methods table-4,eskf-ped --csv "$out/$n-lags/irb-2.csv" > /dev/null
done
/usr/bin/python3 scripts/accuracy_tables.py "$out" $walks > "$out/tables.md"
if [ "$update" = 1 ]; then
  /usr/bin/python3 - "$out/tables.md" docs/accuracy.md <<'PY'
import sys
tables = open(sys.argv[1]).read()
doc = open(sys.argv[2]).read()
begin, end = "<!-- tables:begin (scripts/accuracy.sh --update-doc) -->", "<!-- tables:end -->"
i, j = doc.index(begin) + len(begin), doc.index(end)
open(sys.argv[2], "w").write(doc[:i] + "\n" + tables + doc[j:])
PY
  echo "accuracy.sh: docs/accuracy.md updated"
else
  cat "$out/tables.md"
fi
