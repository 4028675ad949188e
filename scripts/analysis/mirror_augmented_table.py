#!/usr/bin/python3
"""The mirror-augmentation table (results/mirror_augmented/): env-2 SAC with and without
`agent.mirror_augmentation`, on both sides of each Table II test, through `huauv report`.

Inputs are per-seed CSVs in the format of `huauv report`'s table2_seeds.csv. Only env-2 SAC rows
are read. A row's side is the Table II side, or the mirror image (y -> -y) when its test is
`Air-Water-mirror` or `air_water_mirror` (the config's test name; likewise water -> air), when
its file name holds `_mirror_`, or when its CSV is given with --plain-mirror (results/mirror/:
the mirror side, with the test column naming the direction).

Writes OUT/seeds.csv with four tests per seed:
  Air-Water, Water-Air                 the Table II sides
  Air-Water-mirror, Water-Air-mirror   their mirror images
  Air-Water both sides, ...            the two sides pooled: one evaluation of 2 x 100 trials
and the methods `SAC` (unaugmented) and `SAC mirror_augmentation=true`. Then
`huauv report --seeds-csv OUT/seeds.csv --out OUT` writes table2.md and its CSVs, and
OUT/side_gap.csv gives per seed and test |success on the Table II side - success on the mirror
side|, and OUT/side_gap_mean.csv its mean per method and test.

A seed given twice for one method, test and side is refused (exit 2, by huauv report).

Usage: mirror_augmented_table.py OUT --augmented CSV... --plain CSV... --plain-mirror CSV...
       [--causes CSV] [--bin build/apps/huauv]
"""
import argparse
import csv
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
AUG = "SAC mirror_augmentation=true"
COLS = ["env", "test", "method", "file", "trials", "t_air_mean", "t_air_std", "t_under_mean", "t_under_std",
        "success_pct", "policy", "seed"]


GAP_COLS = ["method", "test", "seed", "table2_side_pct", "mirror_side_pct", "gap_pct"]


def write_side_gap(out, gaps):
    """OUT/side_gap.csv, one row per seed and test, and OUT/side_gap_mean.csv, the mean gap per
    method and test: two files, so that every column keeps one type."""
    with open(os.path.join(out, "side_gap.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=GAP_COLS, lineterminator="\n")
        w.writeheader()
        w.writerows(gaps)
    with open(os.path.join(out, "side_gap_mean.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["method", "test", "seeds", "mean_gap_pct"], lineterminator="\n")
        w.writeheader()
        for method in ("SAC", AUG):
            for direction in ("Air-Water", "Water-Air"):
                g = [float(x["gap_pct"]) for x in gaps if x["method"] == method and x["test"] == direction]
                if g:
                    w.writerow({"method": method, "test": direction, "seeds": len(g),
                                "mean_gap_pct": f"{sum(g) / len(g):.2f}"})


def fail(msg):
    print(f"mirror_augmented_table: {msg}", file=sys.stderr)
    sys.exit(2)


def read(path, method, mirror_csv):
    """(method, direction, side, seed) -> row of the env-2 SAC lines of one CSV."""
    try:
        with open(path, newline="") as f:
            lines = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    missing = [c for c in ("env", "test", "method", "file", "trials", "success_pct") if lines and c not in lines[0]]
    if missing:
        fail(f"{path}: no column {', '.join(missing)} (huauv report's table2_seeds.csv format)")
    out = []
    for no, l in enumerate(lines, start=2):
        if l.get("env") != "2" or l.get("method", "").split(" ")[0] != "SAC":
            continue
        # Table II's label (Air-Water) or the config's test name (air_water_mirror).
        test = l["test"].lower().replace("-", "_")
        base = test[:-len("_mirror")] if test.endswith("_mirror") else test
        direction = {"air_water": "Air-Water", "water_air": "Water-Air"}.get(base)
        if direction is None:
            fail(f"{path}:{no}: test '{l['test']}' is not Air-Water, Water-Air or their mirror image")
        mirror = mirror_csv or base != test or "_mirror_" in l["file"]
        m = re.search(r"_s(\d+)$", os.path.splitext(os.path.basename(l["file"]))[0])
        seed = l.get("seed") or (m.group(1) if m else "")
        if not seed:
            fail(f"{path}:{no}: no training seed in the seed column or the file name {l['file']}")
        out.append(((method, direction, mirror, seed), dict(l, seed=seed), f"{path}:{no}"))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--augmented", nargs="+", default=[], help="report CSVs of the augmented runs")
    ap.add_argument("--plain", nargs="+", default=[], help="CSVs of unaugmented runs (side by test/file)")
    ap.add_argument("--plain-mirror", nargs="+", default=[], help="CSVs of unaugmented runs, all mirror side")
    ap.add_argument("--causes", help="passed to huauv report: the measured cause of a row outside the paper's value")
    ap.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.dirname(HERE)), "build", "apps", "huauv"))
    a = ap.parse_args()
    if not a.augmented or not (a.plain or a.plain_mirror):
        fail("give --augmented and --plain/--plain-mirror CSVs")
    rows = {}
    for paths, method, mirror in ((a.augmented, AUG, False), (a.plain, "SAC", False), (a.plain_mirror, "SAC", True)):
        for p in paths:
            for key, row, where in read(p, method, mirror):
                if key in rows:
                    fail(f"{where}: {key[0]} {key[1]} {'mirror' if key[2] else 'Table II'} side, seed {key[3]}: "
                         f"given twice (also {rows[key][1]})")
                rows[key] = (row, where)
    os.makedirs(a.out, exist_ok=True)
    out_rows, gaps = [], []
    seeds = sorted({k[3] for k in rows}, key=int)
    for method in ("SAC", AUG):
        for direction in ("Air-Water", "Water-Air"):
            for seed in seeds:
                sides = [rows.get((method, direction, m, seed)) for m in (False, True)]
                for (r, _), m in ((s, m) for s, m in zip(sides, (False, True)) if s):
                    out_rows.append(dict({c: r.get(c, "") for c in COLS}, method=method,
                                         test=direction + ("-mirror" if m else "")))
                if not all(sides):
                    continue
                (t2, _), (mi, _) = sides
                n1, n2 = int(t2["trials"]), int(mi["trials"])
                k = round(float(t2["success_pct"]) * n1 / 100) + round(float(mi["success_pct"]) * n2 / 100)
                pooled = {c: "" for c in COLS}

                # Mean and population std (huauv eval's) of the two sides' trials together.
                for t in ("t_air", "t_under"):
                    m1, m2 = float(t2[t + "_mean"]), float(mi[t + "_mean"])
                    s1, s2 = float(t2[t + "_std"]), float(mi[t + "_std"])
                    m = (n1 * m1 + n2 * m2) / (n1 + n2)
                    var = (n1 * (s1 * s1 + (m1 - m) ** 2) + n2 * (s2 * s2 + (m2 - m) ** 2)) / (n1 + n2)
                    pooled[t + "_mean"], pooled[t + "_std"] = f"{m:.4f}", f"{var ** 0.5:.4f}"
                pooled.update(env="2", test=direction + " both sides", method=method, seed=seed,
                              file=f"{t2['file']}+{mi['file']}", trials=str(n1 + n2),
                              success_pct=f"{100.0 * k / (n1 + n2):.2f}", policy=t2.get("policy", ""))
                out_rows.append(pooled)
                gaps.append({"method": method, "test": direction, "seed": seed,
                             "table2_side_pct": t2["success_pct"], "mirror_side_pct": mi["success_pct"],
                             "gap_pct": f"{abs(float(t2['success_pct']) - float(mi['success_pct'])):.2f}"})
    with open(os.path.join(a.out, "seeds.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLS, lineterminator="\n")
        w.writeheader()
        w.writerows(out_rows)
    write_side_gap(a.out, gaps)
    cmd = [a.bin, "report", "--seeds-csv", os.path.join(a.out, "seeds.csv"), "--out", a.out]
    r = subprocess.run(cmd + (["--causes", a.causes] if a.causes else []), stdout=subprocess.DEVNULL)
    if r.returncode:
        sys.exit(r.returncode)
    print(f"wrote {a.out}/seeds.csv, {a.out}/side_gap.csv, {a.out}/side_gap_mean.csv and huauv report's tables")


if __name__ == "__main__":
    main()
