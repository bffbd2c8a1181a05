"""Formats the `irbnav table --csv` files of scripts/accuracy.sh as the Markdown of docs/accuracy.md.

Usage: accuracy_tables.py OUT_DIR WALK... (standard library only)."""
import csv
import os
import sys

CASES = [("table-3", "without bias estimation, wavelet-denoised (db4, level 7, offline)"),
         ("table-4", "drift from the fixes, bias estimated (the paper's method)"),
         ("table-6", "without bias estimation"),
         ("table-7", "without drift estimation"),
         ("eskf", "the error-state filter (beyond the paper; tuned on iPhone5 texting)"),
         ("eskf-ped", "the filter with level walking and the walking speed (instantaneous)"),
         ("hold", "hold the last fix (no IMU)"),
         ("constant-velocity", "constant velocity from the last two fixes (no IMU)")]
INTERVALS = ["1", "2", "5"]
SETTINGS = [("exact", "0", "exact fixes, no latency"), ("exact", "2", "exact fixes, 2 s latency"),
            ("irb", "0", "IRB-like fixes (0.3 m, 1°), no latency"), ("irb", "2", "IRB-like fixes (0.3 m, 1°), 2 s latency")]
# The error-state filter's first targets: 2D 67 %, median over the walks, at 1 / 2 / 5 s.
TARGETS = [("irb", "2", "IRB-like fixes (0.3 m, 1°), 2 s latency", ["0.9", "1.0", "1.6"]),
           ("exact", "0", "exact fixes, no latency", ["0.04", "0.10", "0.50"]),
           ("exact", "2", "exact fixes, 2 s latency", ["0.30", "0.45", "0.90"])]
# The paper's figures known here (Dabove, Ghinamo, Lingua 2015, via the brief and ../shared/docs/anchors.md).
PAPER = {"1": "0.14 mean", "2": "0.5 (67 %)", "5": "2-4"}


def load(path):
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[(r["case"], r["interval_s"].rstrip("0").rstrip(".") if "." in r["interval_s"] else r["interval_s"],
                  r["error"])] = r
    return rows


def cell(r):
    if r is None or r["status"] != "ok":
        return "– | – | –"
    return f'{float(r["mean_m"]):.2f} | {float(r["p67_m"]):.2f} | {float(r["p95_m"]):.2f}'


def main():
    out, walks = sys.argv[1], [os.path.basename(w) for w in sys.argv[2:]]
    head = "| walk | error | " + " | ".join(f"{i} s mean | {i} s 67 % | {i} s 95 %" for i in INTERVALS) + " |\n"
    rule = "|---|---|" + "---:|---:|---:|" * len(INTERVALS) + "\n"
    print("### The paper's method (table-4), in the paper's layout: exact fixes, no latency\n")
    print(head + rule, end="")
    for w in walks:
        rows = load(f"{out}/{w}/exact-0.csv")
        for e in ("E", "N", "2D"):
            print(f"| {w} | {e} | " + " | ".join(cell(rows.get(("table-4", i, e))) for i in INTERVALS) + " |")
    print("| paper (its summary figures) | 2D | " + " | ".join(f"{PAPER[i]} | |" for i in INTERVALS) + " |\n")
    for kind, lat, title in SETTINGS:
        print(f"### 2D error, {title}\n")
        print(head.replace("| walk | error |", "| walk | configuration |") + rule, end="")
        for w in walks:
            rows = load(f"{out}/{w}/{kind}-{lat}.csv")
            for case, name in CASES:
                print(f"| {w} | {case}: {name} | " + " | ".join(cell(rows.get((case, i, "2D"))) for i in INTERVALS) + " |")
        print()
    print("### The error-state filter against issue 8's targets (2D 67 %, median of the walks)\n")
    print("| setting | " + " | ".join(f"{i} s: eskf (eskf-ped) | {i} s: target | {i} s: paper's method | {i} s: hold" for i in INTERVALS)
          + " |")
    print("|---|" + "---:|---:|---:|---:|" * len(INTERVALS))
    for kind, lat, title, target in TARGETS:
        per = [load(f"{out}/{w}/{kind}-{lat}.csv") for w in walks]
        def median(case, i, digits=2):
            v = sorted(float(r[(case, i, "2D")]["p67_m"]) for r in per if (case, i, "2D") in r and r[(case, i, "2D")]["status"] == "ok")
            return f"{v[len(v) // 2]:.{digits}f}" if v else "–"
        cells = []
        for i, t in zip(INTERVALS, target):
            # The filter's to 3 decimals: they are read against the targets.
            cells += [median("eskf", i, 3) + " (ped " + median("eskf-ped", i, 3) + ")", t, median("table-4", i),
                      median("hold", i)]
        print(f"| {title} | " + " | ".join(cells) + " |")
    print()
    print("### With each stream's lag taken off (`import-tyrex --stream-lags estimate`)\n")
    print("2D mean error, m: the recording's own alignment → each stream's estimated lag taken off.\n")
    print("| walk | lags taken off | configuration | " + " | ".join(f"{i} s mean" for i in INTERVALS) + " |")
    print("|---|---|---|" + "---:|" * len(INTERVALS))
    for w in walks:
        lags = "–"
        with open(f"{out}/{w}-lags/imu.csv") as f:
            for line in f:
                if not line.startswith("#"):
                    break
                if "stream lags taken off" in line:
                    acc = line.split("accelerometer ")[1].split(" ms")[0]
                    gyr = line.split("gyroscope ")[1].split(" ms")[0]
                    lags = f"accel {acc} ms, gyro {gyr} ms"
        for kind, lat, title in (("exact", "0", "exact fixes, no latency"), ("irb", "2", "IRB-like, 2 s late")):
            before, after = load(f"{out}/{w}/{kind}-{lat}.csv"), load(f"{out}/{w}-lags/{kind}-{lat}.csv")
            for case in ("table-4", "eskf-ped"):
                def mean(rows, i):
                    r = rows.get((case, i, "2D"))
                    return f'{float(r["mean_m"]):.2f}' if r is not None and r["status"] == "ok" else "–"
                print(f"| {w} | {lags} | {case}, {title} | " +
                      " | ".join(f"{mean(before, i)} → {mean(after, i)}" for i in INTERVALS) + " |")
    print()
    print("Metres. Mean, 67th and 95th percentile of the error of every output row (the real-time estimate at "
          "each IMU sample) against the motion capture. Generated by `bash scripts/accuracy.sh --update-doc`.")


main()
