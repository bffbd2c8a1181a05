"""Leave-one-phone-out cross-validation of the error-state filter's tuning on the 24 Tyrex walks.

Usage: accuracy_cv.py IRBNAV WALKS_DIR OUT_DIR [--jobs N] [--grid quick|full]   (standard library only)

WALKS_DIR holds one imported walk per folder (imu.csv, truth.csv: `irbnav import-tyrex`), named
Thibaud_<phone>_<Dist|NoDist>_<mode>. For every configuration of the grid, every walk and every setting
(IRB-like fixes 2 s late, exact fixes on time, exact fixes 2 s late, IRB-like fixes with 5 % outliers, IRB-like
fixes stating twice their noise) it runs `irbnav table` once (intervals
1, 2 and 5 s, measured after the third fix has arrived) and keeps the 2D 67 % error. Then, for each phone
in turn, it chooses the configuration with the best score on the other two phones' walks and reports that
configuration's figures on the held-out phone's walks. The score of a configuration on a set of walks is
the mean, over settings and intervals, of log(median over the walks of its error / median of holding the
last fix): every setting weighs alike, whatever its scale. Then, for the configurations chosen, it runs
the grid of the 95 % radius's two parameters (they do not move the estimate), chooses per fold the pair
whose pooled share of rows within the radius is nearest 94 % in its worst (setting, interval) cell on the
training walks, and reports that share on the held-out walks. Then, unless --no-by-mode, the constraints by carrying mode: for each fold, starting from the configuration
it chose, each mode's option (--ped-steady for the Texting and AR walks, --ped-at-ear for Phoning,
--ped-swinging for Swinging: MODE_GRID's values, "keep" first) is chosen by the same score on the training
phones' walks of that mode, each mode alone (the others kept: a mode's option moves the other walks only
where their mode is misdetected); the three choices together are the fold's configuration, scored on
the held-out phone. Then the fixes' noise learnt online (LEARNING_GRID's fix counts, or off), chosen by the same
score on the training walks, for the configuration so far. Every run of a walk (unless --no-lever-arm) takes the fixes' lever arm calibrated on
its phone's other walks (calibrate_lever_arms). Results are cached in OUT_DIR/runs (a run is named by its command line), so a second
call only runs what changed. Writes OUT_DIR/cv.json and prints
the Markdown of docs/accuracy.md's cross-validation section.
"""
import argparse
import concurrent.futures
import csv
import hashlib
import itertools
import json
import math
import os
import statistics
import subprocess
import sys

PHONES = ["iPhone4S", "iPhone5", "Nexus5"]
INTERVALS = ["1", "2", "5"]
SETTINGS = [
    ("irb-2", "IRB-like fixes (0.3 m, 1°), 2 s late", ["--latency", "2", "--sigma-pos", "0.3", "--sigma-att-deg", "1"]),
    ("exact-0", "exact fixes, on time", ["--latency", "0"]),
    ("exact-2", "exact fixes, 2 s late", ["--latency", "2"]),
    ("irb-2-outliers", "IRB-like fixes 2 s late, 5 % of them 5 m and 20° off",
     ["--latency", "2", "--sigma-pos", "0.3", "--sigma-att-deg", "1", "--outliers", "0.05", "--outlier-m", "5",
      "--outlier-deg", "20"]),
    ("irb-2-overstated", "IRB-like fixes 2 s late, stating twice their noise",
     ["--latency", "2", "--sigma-pos", "0.3", "--sigma-att-deg", "1", "--stated-scale", "2"]),
]
# The parameters tuned, each an `irbnav table` option, and the values tried. The method is a parameter too.
GRIDS = {
    "quick": {
        "--methods": ["eskf-ped"],
        "--ped-standstill-std": ["0", "0.3"],
        "--ped-speed-sigma": ["0.2", "0.4"],
        "--ped-speed-window": ["0", "1"],
        "--ped-direction-sigma": ["0", "0.3", "0.6", "1"],
        "--ped-gyro-inflation": ["1", "2"],
        "--ped-learning-max-sigma": ["0.15", "0.3"],
    },
    "full": {
        "--methods": ["eskf-ped"],
        "--attitude-floor-deg": ["1", "2"],
        "--noise-scale": ["1", "1.5"],
        "--ped-standstill-std": ["0", "0.3", "0.6"],
        "--ped-standstill-sigma": ["0.05", "0.2"],
        "--ped-speed-sigma": ["0.2", "0.4"],
        "--ped-speed-window": ["0", "1"],
        "--ped-direction-sigma": ["0", "0.6"],
        "--huber": ["0", "2"],
    },
}


# The carrying modes' options and the walks' labels each covers; the candidates of each mode's option.
MODES = [("--ped-steady", ("Texting", "AR")), ("--ped-at-ear", ("Phoning",)), ("--ped-swinging", ("Swinging",))]
MODE_GRID = {"speed-sigma": [None, "0", "0.2", "0.8"], "direction-sigma": [None, "0", "0.3", "1"]}


def mode_candidates():
    """Each candidate as the option's value ("" keeps the configuration's constraints), "keep" first."""
    out = []
    for values in itertools.product(*MODE_GRID.values()):
        out.append(",".join(f"{k}={v}" for k, v in zip(MODE_GRID.keys(), values) if v is not None))
    return out


def label_of(walk):
    return walk.split("_")[3]


def with_mode(config, option, value):
    return config + ((option, value),) if value else config


def run_all(a, jobs, table, what):
    """Runs the (key, walk, args) jobs not in the table yet and stores their errors in the table."""
    todo = [(k, w, args) for k, w, args in jobs if k not in table]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        futures = {pool.submit(run_table, a.irbnav, f"{a.walks_dir}/{w}", a.out_dir, args): k for k, w, args in todo}
        for n, f in enumerate(concurrent.futures.as_completed(futures), 1):
            table[futures[f]] = f.result()[0]
            if n % 200 == 0 or n == len(todo):
                print(f"accuracy_cv.py: {what} {n}/{len(todo)} runs", file=sys.stderr)


def by_mode(a, table, config, train, walks):
    """The configuration with each carrying mode's option chosen on the training walks of that mode."""
    jobs = []
    for option, labels in MODES:
        mode_walks = [w for w in train if label_of(w) in labels]
        for value in mode_candidates():
            c = with_mode(config, option, value)
            jobs += [((c, s, w), w, config_args(c) + sargs) for s, _, sargs in SETTINGS for w in mode_walks]
    run_all(a, jobs, table, "by mode")
    final = config
    for option, labels in MODES:
        mode_walks = [w for w in train if label_of(w) in labels]
        value = min(mode_candidates(), key=lambda v: score(table, with_mode(config, option, v), mode_walks))
        final = with_mode(final, option, value)
    run_all(a, [((final, s, w), w, config_args(final) + sargs) for s, _, sargs in SETTINGS for w in walks], table,
            "by mode, chosen")
    return final


# The fixes' noise learnt online (docs/eskf.md, "Fix noise learnt online"): "" keeps it off (the default).
LEARNING_OPTION = "--fix-noise-learning"
LEARNING_GRID = ["", "5", "10", "20"]


def by_learning(a, table, config, train, walks):
    """The configuration with the fixes' noise learning chosen by the score on the training walks."""
    cands = [with_mode(config, LEARNING_OPTION, v) for v in LEARNING_GRID]
    jobs = [((c, s, w), w, config_args(c) + sargs) for c in cands for s, _, sargs in SETTINGS for w in walks]
    run_all(a, jobs, table, "fix noise learning")
    return min(cands, key=lambda c: score(table, c, train))


def phone_of(walk):
    return walk.split("_")[1]


# Each walk's lever arm (`--lever-arm-m`), calibrated on the other walks of its phone (calibrate_lever_arms).
LEVER_ARMS = {}


def calibrate_lever_arms(irbnav, walks_dir, walks):
    """`irbnav lever-arm` on every walk; each walk then gets the per-axis median of its phone's other walks'
    estimates (those the tool accepted): a rig's calibration from other recordings, never the scored walk's
    own truth. Returns {walk: (estimate or None, value used)}."""
    own = {}
    for w in walks:
        r = subprocess.run([irbnav, "lever-arm", "--imu", f"{walks_dir}/{w}/imu.csv", "--truth",
                            f"{walks_dir}/{w}/truth.csv"], capture_output=True, text=True)
        line = next((x for x in r.stdout.splitlines() if "--lever-arm-m" in x), None)
        own[w] = [float(v) for v in line.split("--lever-arm-m ")[1].split()[0].split(",")] if r.returncode == 0 and line else None
    out = {}
    for w in walks:
        others = [own[v] for v in walks if v != w and phone_of(v) == phone_of(w) and own[v] is not None]
        used = [statistics.median(o[i] for o in others) for i in range(3)] if others else [0.0, 0.0, 0.0]
        out[w] = (own[w], used)
        LEVER_ARMS[w] = ",".join(f"{x:.4f}" for x in used)
    return out


def run_table(irbnav, walk_dir, out_dir, args):
    lever = LEVER_ARMS.get(os.path.basename(walk_dir))
    cmd = [irbnav, "table", "--imu", f"{walk_dir}/imu.csv", "--truth", f"{walk_dir}/truth.csv", "--seed", "1",
           "--after-fixes", "3"] + args + (["--lever-arm-m", lever] if lever else [])
    key = hashlib.sha1(" ".join(cmd).encode()).hexdigest()[:16]
    path = f"{out_dir}/runs/{key}.csv"
    if not os.path.exists(path):
        subprocess.run(cmd + ["--csv", path + ".tmp"], check=True, stdout=subprocess.DEVNULL)
        os.replace(path + ".tmp", path)
    errors, cover = {}, {}
    with open(path) as f:
        for r in csv.DictReader(f):
            if r["error"] == "2D":
                t = r["interval_s"].split(".")[0]
                errors[t] = float(r["p67_m"]) if r["status"] == "ok" else math.inf
                rows = int(r["rows"]) if r["status"] == "ok" else 0
                within = float(r["within_r95"]) if r.get("within_r95") else 0.0
                cover[t] = (within * rows, rows)
    return errors, cover


# The reported 95 % radius's two parameters, chosen after the accuracy's (they do not move the estimate): the
# pair whose pooled coverage, over every setting and interval of the training walks, is nearest 94 % at worst.
RADIUS_GRID = {"--radius-scale": ["1.3", "1.45", "1.6", "2"], "--radius-learning": ["0", "5", "10"]}
RADIUS_TARGET = 0.94


def coverage(cover, config, radius, walks):
    """Pooled share of rows within the radius, per setting, [1 s, 2 s, 5 s]."""
    out = {}
    for s, _, _ in SETTINGS:
        out[s] = []
        for t in INTERVALS:
            inside = sum(cover[(config, radius, s, w)][t][0] for w in walks)
            rows = sum(cover[(config, radius, s, w)][t][1] for w in walks)
            out[s].append(inside / rows if rows else 0.0)
    return out


def radius_miss(cover, config, radius, walks):
    return max(abs(c - RADIUS_TARGET) for v in coverage(cover, config, radius, walks).values() for c in v)


def config_args(config):
    return [x for k, v in config for x in (k, v)]


def config_name(config):
    return " ".join(f"{k} {v}" for k, v in config)


def score(table, config, walks):
    """Mean over settings and intervals of log(median error / median hold error) on these walks."""
    terms = []
    for s, _, _ in SETTINGS:
        for t in INTERVALS:
            m = statistics.median(table[(config, s, w)][t] for w in walks)
            h = statistics.median(table[("hold", s, w)][t] for w in walks)
            terms.append(math.log(m / h))
    return sum(terms) / len(terms)


def table_configs(table):
    return {k[0] for k in table if k[0] != "hold"}


def medians(table, config, walks):
    return {s: [statistics.median(table[(config, s, w)][t] for w in walks) for t in INTERVALS] for s, _, _ in SETTINGS}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("irbnav")
    ap.add_argument("walks_dir")
    ap.add_argument("out_dir")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--grid", choices=sorted(GRIDS), default="full")
    ap.add_argument("--no-by-mode", action="store_true", help="leaves out the constraints by carrying mode")
    ap.add_argument("--no-lever-arm", action="store_true",
                    help="the fixes at the IMU's point (no lever arm calibrated from the phone's other walks)")
    ap.add_argument("--param", action="append", default=[], metavar="OPTION=V1,V2,...",
                    help="replaces or adds one parameter of the grid (an irbnav table option and its values)")
    a = ap.parse_args()
    walks = sorted(d for d in os.listdir(a.walks_dir) if os.path.exists(f"{a.walks_dir}/{d}/truth.csv"))
    if sorted({phone_of(w) for w in walks}) != sorted(PHONES):
        sys.exit(f"accuracy_cv.py: {a.walks_dir} must hold walks of {', '.join(PHONES)}")
    os.makedirs(f"{a.out_dir}/runs", exist_ok=True)
    levers = {} if a.no_lever_arm else calibrate_lever_arms(a.irbnav, a.walks_dir, walks)
    grid = dict(GRIDS[a.grid])
    for p in a.param:
        name, _, values = p.partition("=")
        grid[name] = values.split(",")
    configs = [tuple(zip(grid.keys(), values)) for values in itertools.product(*grid.values())]
    jobs = [("hold", s, w, ["--methods", "hold"] + sargs) for s, _, sargs in SETTINGS for w in walks]
    jobs += [(c, s, w, config_args(c) + sargs) for c in configs for s, _, sargs in SETTINGS for w in walks]
    table = {}
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        futures = {pool.submit(run_table, a.irbnav, f"{a.walks_dir}/{w}", a.out_dir, args): (c, s, w)
                   for c, s, w, args in jobs}
        for n, f in enumerate(concurrent.futures.as_completed(futures), 1):
            table[futures[f]] = f.result()[0]
            if n % 200 == 0 or n == len(jobs):
                print(f"accuracy_cv.py: {n}/{len(jobs)} runs", file=sys.stderr)
    folds, chosen = [], {}
    for held in PHONES:
        train = [w for w in walks if phone_of(w) != held]
        test = [w for w in walks if phone_of(w) == held]
        best = min(configs, key=lambda c: score(table, c, train))
        fold = {"held_out": held, "grid_chosen": config_name(best),
                "grid_held_out_medians": medians(table, best, test)}
        if not a.no_by_mode:
            best = by_mode(a, table, best, train, walks)
        fold["modes_chosen"] = config_name(best)
        fold["modes_held_out_medians"] = medians(table, best, test)
        best = by_learning(a, table, best, train, walks)
        chosen[held] = best
        fold.update({"chosen": config_name(best), "train_score": score(table, best, train),
                     "held_out_medians": medians(table, best, test), "hold_medians": medians(table, "hold", test),
                     "in_sample_medians": medians(table, best, train), "test_walks": test})
        folds.append(fold)
    # The held-out figures of all 24 walks together: each walk scored with the configuration its fold chose.
    pooled, grid_pooled, modes_pooled = {}, {}, {}
    by_name = {config_name(c): c for c in table_configs(table)}
    for s, _, _ in SETTINGS:
        pooled[s] = [statistics.median(table[(chosen[phone_of(w)], s, w)][t] for w in walks) for t in INTERVALS]
        modes_pooled[s] = [statistics.median(table[(by_name[f["modes_chosen"]], s, w)][t]
                                             for f in folds for w in f["test_walks"]) for t in INTERVALS]
        grid_pooled[s] = [statistics.median(table[(next(c for c in configs if config_name(c) == f["grid_chosen"]), s, w)][t]
                                            for f in folds for w in f["test_walks"]) for t in INTERVALS]
    hold_all = medians(table, "hold", walks)
    best_all = min(configs, key=lambda c: score(table, c, walks))
    if not a.no_by_mode:
        best_all = by_mode(a, table, best_all, walks, walks)
    before_learning = best_all
    best_all = by_learning(a, table, best_all, walks, walks)
    learning_all = {v or "off": medians(table, with_mode(before_learning, LEARNING_OPTION, v), walks)
                    for v in LEARNING_GRID}
    radius = radius_cv(a, chosen, folds, best_all, walks)
    per_walk = {w: {"best": table[(best_all, "irb-2", w)], "hold": table[("hold", "irb-2", w)]} for w in walks}
    result = {"grid": {k: v for k, v in grid.items()}, "folds": folds, "held_out_pooled": pooled,
              "by_mode": not a.no_by_mode, "grid_held_out_pooled": grid_pooled,
              "modes_held_out_pooled": modes_pooled, "learning_grid": LEARNING_GRID, "learning_all": learning_all,
              "lever_arms": {w: {"own": v[0], "used": v[1]} for w, v in levers.items()},
              "per_walk_irb_2": per_walk,
              "hold_all": hold_all, "in_sample_best": config_name(best_all), "radius": radius,
              "in_sample_best_medians": medians(table, best_all, walks),
              "per_config": {config_name(c): {"score_all": score(table, c, walks),
                                              "medians_all": medians(table, c, walks)} for c in configs}}
    with open(f"{a.out_dir}/cv.json", "w") as f:
        json.dump(result, f, indent=1)
    print(markdown(result))


def radius_cv(a, chosen_by_fold, folds, best_all, walks):
    """The radius's parameters per fold, for the configuration the fold chose; coverage held out and in sample."""
    radii = [tuple(zip(RADIUS_GRID.keys(), v)) for v in itertools.product(*RADIUS_GRID.values())]
    by_name = {config_name(c): c for c in chosen_by_fold.values()}
    chosen = set(chosen_by_fold.values()) | {best_all}
    jobs = [(c, r, s, w, config_args(c) + config_args(r) + sargs)
            for c in chosen for r in radii for s, _, sargs in SETTINGS for w in walks]
    cover = {}
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        futures = {pool.submit(run_table, a.irbnav, f"{a.walks_dir}/{w}", a.out_dir, args): (c, r, s, w)
                   for c, r, s, w, args in jobs}
        for n, f in enumerate(concurrent.futures.as_completed(futures), 1):
            cover[futures[f]] = f.result()[1]
            if n % 200 == 0 or n == len(jobs):
                print(f"accuracy_cv.py: radius {n}/{len(jobs)} runs", file=sys.stderr)
    out = {"grid": RADIUS_GRID, "target": RADIUS_TARGET, "folds": []}
    inside = {s: [[0.0, 0] for _ in INTERVALS] for s, _, _ in SETTINGS}
    for f in folds:
        c = by_name[f["chosen"]]
        train = [w for w in walks if w not in f["test_walks"]]
        best = min(radii, key=lambda r: radius_miss(cover, c, r, train))
        out["folds"].append({"held_out": f["held_out"], "chosen": config_name(best),
                             "held_out_coverage": coverage(cover, c, best, f["test_walks"]),
                             "in_sample_coverage": coverage(cover, c, best, train)})
        for s, _, _ in SETTINGS:
            for i, t in enumerate(INTERVALS):
                for w in f["test_walks"]:
                    inside[s][i][0] += cover[(c, best, s, w)][t][0]
                    inside[s][i][1] += cover[(c, best, s, w)][t][1]
    out["held_out_pooled"] = {s: [x / n if n else 0.0 for x, n in v] for s, v in inside.items()}
    best = min(radii, key=lambda r: radius_miss(cover, best_all, r, walks))
    out["in_sample_best"] = config_name(best)
    out["in_sample_coverage"] = coverage(cover, best_all, best, walks)
    out["per_radius_all"] = {config_name(r): coverage(cover, best_all, r, walks) for r in radii}
    return out


def learning_of(name):
    """The learning option in a configuration's name, or "off"."""
    return f"{LEARNING_OPTION} {name.split(LEARNING_OPTION + ' ')[1].split()[0]}" if LEARNING_OPTION in name else "off"


def pct3(v):
    return " / ".join(f"{100 * x:.1f}" for x in v)


def fmt3(v):
    return " / ".join(f"{x:.2f}" for x in v)


def lever_markdown(levers):
    """Per phone: the range of the walks' own estimates and of the values used (cm)."""
    if not levers:
        return ["Lever arm: none (`--no-lever-arm`): the fixes and the scoring at the IMU's point.", ""]
    out = ["The fixes' reference point from the IMU (`--lever-arm-m`, cm in the IMU's frame): each walk gets the "
           "per-axis median of `irbnav lever-arm` on its phone's other walks (a rig calibration; a walk's own truth "
           "never calibrates it).", "", "| phone | the walks' own estimates, x / y / z (min to max) | used |",
           "|---|---|---|"]
    for p in PHONES:
        ws = [w for w in levers if phone_of(w) == p]
        own = [levers[w]["own"] for w in ws if levers[w]["own"] is not None]
        used = [levers[w]["used"] for w in ws]
        rng = lambda vals, i: f"{100 * min(v[i] for v in vals):.1f} to {100 * max(v[i] for v in vals):.1f}"
        out.append(f"| {p} | {' / '.join(rng(own, i) for i in range(3)) if own else 'none accepted'} "
                   f"({len(own)} of {len(ws)} accepted) | {' / '.join(rng(used, i) for i in range(3))} |")
    return out + [""]


def markdown(r):
    grid = "; ".join(f"`{k}` {', '.join(v)}" for k, v in r["grid"].items())
    out = lever_markdown(r.get("lever_arms")) + [f"Grid ({len(r['per_config'])} configurations): {grid}.", "",
           "| fold: held-out phone | chosen on the other two phones | setting | held out (1 / 2 / 5 s) | "
           "hold the last fix | ratio | in sample |", "|---|---|---|---|---|---|---|"]
    for f in r["folds"]:
        for s, label, _ in SETTINGS:
            ho, h, ins = f["held_out_medians"][s], f["hold_medians"][s], f["in_sample_medians"][s]
            out.append(f'| {f["held_out"]} | `{f["chosen"]}` | {label} | {fmt3(ho)} | {fmt3(h)} | '
                       f'{" / ".join(f"{a / b:.2f}" for a, b in zip(ho, h))} | {fmt3(ins)} |')
    out += ["", "| all 24 walks, each scored held out | held out (1 / 2 / 5 s) | hold the last fix | ratio | "
                "in sample (best on all 24) |", "|---|---|---|---|---|"]
    for s, label, _ in SETTINGS:
        ho, h, ins = r["held_out_pooled"][s], r["hold_all"][s], r["in_sample_best_medians"][s]
        out.append(f'| {label} | {fmt3(ho)} | {fmt3(h)} | {" / ".join(f"{a / b:.2f}" for a, b in zip(ho, h))} | '
                   f'{fmt3(ins)} |')
    learnt = ", ".join(f"`{LEARNING_OPTION} {v}`" if v else "off" for v in r["learning_grid"])
    modes = "; ".join(f"`{o}` on the {'/'.join(l)} walks" for o, l in MODES)
    cands = ", ".join(f"`{c}`" if c else "keep" for c in mode_candidates())
    picks = "; ".join(f'{f["held_out"]}: {learning_of(f["chosen"])}' for f in r["folds"])
    stages = (f"Then the constraints by carrying mode, each mode's option chosen on the training phones' walks of that "
              f"mode ({modes}) among: {cands}. " if r["by_mode"] else "")
    out += ["", stages + f"Then the fixes' noise learnt online, chosen on the training phones among {learnt} "
                f"(the folds chose {picks}). Held out, all 24 walks:", "",
            "| setting | the grid's choice alone | with the constraints by carrying mode | with the noise learning "
            "chosen (the folds' final) | hold the last fix |", "|---|---|---|---|---|"]
    for s, label, _ in SETTINGS:
        out.append(f'| {label} | {fmt3(r["grid_held_out_pooled"][s])} | {fmt3(r["modes_held_out_pooled"][s])} | '
                   f'{fmt3(r["held_out_pooled"][s])} | {fmt3(r["hold_all"][s])} |')
    cands = [v or "off" for v in r["learning_grid"]]
    out += ["", "The fixes' noise learning on all 24 walks (in sample, with the in-sample best's other parameters): "
                "2D 67 %, m, at 1 / 2 / 5 s:", "",
            "| setting | " + " | ".join(f"`{LEARNING_OPTION} {c}`" if c != "off" else "off" for c in cands) + " |",
            "|---|" + "---|" * len(cands)]
    for s, label, _ in SETTINGS:
        out.append(f"| {label} | " + " | ".join(fmt3(r["learning_all"][c][s]) for c in cands) + " |")
    out += ["", f'In sample, the best configuration on all 24 walks is `{r["in_sample_best"]}`. Its figures walk by '
                "walk, IRB-like fixes 2 s late (2D 67 %, m, at 1 / 2 / 5 s):", "",
            "| walk | eskf-ped | hold the last fix |", "|---|---|---|"]
    for w, v in r["per_walk_irb_2"].items():
        out.append(f'| {w} | {fmt3([v["best"][t] for t in INTERVALS])} | {fmt3([v["hold"][t] for t in INTERVALS])} |')
    rad = r["radius"]
    grid = "; ".join(f"`{k}` {', '.join(v)}" for k, v in rad["grid"].items())
    out += ["", f"The 95 % radius (`r95_m`): share of the rows whose 2D error is within it, %, pooled over the walks, "
                f"at 1 / 2 / 5 s. Its parameters ({grid}) are chosen per fold, after the accuracy's, on the two "
                f"training phones: the pair whose worst setting and interval is nearest {100 * rad['target']:.0f} %.",
            "", "| fold: held-out phone | radius chosen on the other two phones | setting | held out | in sample |",
            "|---|---|---|---|---|"]
    for f in rad["folds"]:
        for s, label, _ in SETTINGS:
            out.append(f'| {f["held_out"]} | `{f["chosen"]}` | {label} | {pct3(f["held_out_coverage"][s])} | '
                       f'{pct3(f["in_sample_coverage"][s])} |')
    out += ["", "| all 24 walks, each scored held out | within the radius, held out | in sample (best on all 24) |",
            "|---|---|---|"]
    for s, label, _ in SETTINGS:
        out.append(f'| {label} | {pct3(rad["held_out_pooled"][s])} | {pct3(rad["in_sample_coverage"][s])} |')
    out += ["", f'In sample, the best radius parameters on all 24 walks are `{rad["in_sample_best"]}`; every pair '
                "tried, on all 24 walks (IRB-like fixes 2 s late · exact on time · exact 2 s late · with outliers · "
                "stating twice their noise):",
            "", "| radius parameters | within the radius, % |", "|---|---|"]
    for name, cov in rad["per_radius_all"].items():
        out.append(f'| `{name}` | {" · ".join(pct3(cov[s]) for s, _, _ in SETTINGS)} |')
    return "\n".join(out)


if __name__ == "__main__":
    main()
