#!/usr/bin/env python3
"""Prints every expectation of every scene and of each of its comparisons against the run.

    python3 resources/scripts/measure_expectations.py                 # every scenes/*.json
    python3 resources/scripts/measure_expectations.py scenes/sandbox.json --app PATH

Runs the headless runner (default build/release/app/dualarm-lab) on each scene, and with
`--comparison N` on each of the scene's comparisons, reads the summary.json it writes (the
comparison's B run from b/summary.json; its A run is the scene's own run) and prints one
tab-separated row per expectation:

    scene  run  solver  metric  measured  min  max  margin  ratio  note

- run: A for the scene, vsN for comparison N (its B run).
- solver: controller.solver of that run (the scene's, or the comparison's override).
- margin: how far the measured value is inside its bound, in the metric's unit
  (max - measured, or measured - min; the smaller of the two when both are given).
- ratio: how many times the measured value the bound allows: max / measured for an upper
  bound, measured / min for a lower bound (the larger of the two, the looser side, when
  both are given); "-" where it means nothing (a bound or value <= 0).
- note: FAIL when the run does not meet the expectation, LOOSE when ratio > --loose (10).

The exit code is 0 when every run ran and met its expectations, 1 when an expectation
failed, 2 when a run could not be made (the runner's stderr is printed).
"""
import argparse
import concurrent.futures
import glob
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def solver_of(scene, overrides):
    solver = scene.get("controller", {}).get("solver", "default")
    for s in overrides:
        path, _, value = s.partition("=")
        if path.strip() == "controller.solver":
            solver = value.strip()
    return solver


def fmt(v, digits=4):
    if v is None:
        return "-"
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, int) or (isinstance(v, float) and v.is_integer() and abs(v) < 1e15):
        return str(int(v))
    return "%.*g" % (digits, v)


def margin_and_ratio(value, lo, hi):
    """Absolute margin inside the bounds and the looseness ratio (None when undefined)."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return None, None
    margins, ratios = [], []
    if hi is not None:
        margins.append(hi - value)
        if value > 0 and hi > 0:
            ratios.append(hi / value)
    if lo is not None:
        margins.append(value - lo)
        if value > 0 and lo > 0:
            ratios.append(value / lo)
    return (min(margins) if margins else None), (max(ratios) if ratios else None)


def run(app, scene_path, comparison, out):
    cmd = [app, "--headless", scene_path, "--quiet", "--out", out]
    if comparison:
        cmd += ["--comparison", str(comparison)]
    summary = os.path.join(out, "b" if comparison else "", "summary.json")
    if os.path.exists(summary):
        os.remove(summary)  # a --keep directory of an earlier run: read only this run's
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in (0, 1):
        return None, "exit %d: %s" % (p.returncode, (p.stderr or p.stdout).strip())
    try:
        with open(summary) as f:
            return json.load(f), None
    except (OSError, ValueError) as e:
        return None, "exit %d but no readable %s (%s)" % (p.returncode, summary, e)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenes", nargs="*", help="scene files (default: scenes/*.json)")
    ap.add_argument("--app", default=os.path.join(ROOT, "build", "release", "app", "dualarm-lab"))
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    ap.add_argument("--loose", type=float, default=10.0, help="ratio above which a bound is LOOSE")
    ap.add_argument("--keep", help="keep the runs' output under this directory")
    a = ap.parse_args()
    if not os.access(a.app, os.X_OK):
        print("measure_expectations: %s is not an executable (build it, or pass --app)" % a.app, file=sys.stderr)
        return 2
    scenes = a.scenes or sorted(glob.glob(os.path.join(ROOT, "scenes", "*.json")))
    if not scenes:
        print("measure_expectations: no scenes", file=sys.stderr)
        return 2

    jobs = []  # (scene name, run label, scene path, comparison number, solver)
    for path in scenes:
        name = os.path.splitext(os.path.basename(path))[0]
        try:
            with open(path) as f:
                sc = json.load(f)
        except (OSError, ValueError):
            sc = {}  # the runner says what is wrong with it (exit 2, an ERROR row)
        jobs.append((name, "A", path, 0, solver_of(sc, [])))
        for k, c in enumerate(sc.get("comparisons", []), start=1):
            jobs.append((name, "vs%d" % k, path, k, solver_of(sc, c.get("set", []))))

    tmp = a.keep or tempfile.mkdtemp(prefix="measure_expectations_")
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        futures = [pool.submit(run, a.app, j[2], j[3], os.path.join(tmp, j[0] + "_" + j[1])) for j in jobs]
        results = [f.result() for f in futures]

    status = 0
    print("\t".join(["scene", "run", "solver", "metric", "measured", "min", "max", "margin", "ratio", "note"]))
    for (name, label, _, _, solver), (summary, err) in zip(jobs, results):
        if err:
            print("\t".join([name, label, solver, "-", "-", "-", "-", "-", "-", "ERROR " + err]))
            status = 2
            continue
        ex = summary.get("expectations", [])
        if not ex:
            print("\t".join([name, label, solver, "(no expectations)", "-", "-", "-", "-", "-", ""]))
        for e in ex:
            value, lo, hi = e.get("value"), e.get("min"), e.get("max")
            margin, ratio = margin_and_ratio(value, lo, hi)
            notes = []
            if not e.get("passed"):
                notes.append("FAIL" + (" (" + e["problem"] + ")" if e.get("problem") else ""))
                status = max(status, 1)
            if ratio is not None and ratio > a.loose:
                notes.append("LOOSE")
            print("\t".join([name, label, solver, e.get("metric", "?"), fmt(value), fmt(lo, 6), fmt(hi, 6),
                             fmt(margin, 3), "-" if ratio is None else "%.3g" % ratio, " ".join(notes)]))
    if not a.keep:
        import shutil
        shutil.rmtree(tmp, ignore_errors=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
