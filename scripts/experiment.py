#!/usr/bin/python3
"""Repeats a swarmchain scenario over seeds and variants, aggregates the paper's metrics, plots them and writes a
Markdown report that puts each measured figure beside the paper's.

    scripts/experiment.py EXPERIMENT.json [--reps R] [--jobs J] [--out DIR] [--swarm BIN] [--analyse-only]

`swarm experiment` runs this script. An experiment file (scenarios/experiments/*.json) names a scenario, a base
seed, variants (each a JSON merge patch applied to the scenario) and the analyses to run; its "paper" object holds
the paper's figures the report compares against. Run r of a variant uses seed (seed + r), so every variant sees the
same worlds. Runs whose summary.json exists are not repeated (an interrupted experiment resumes).

Uses the system interpreter (/usr/bin/python3) so that Debian's python3-matplotlib and python3-numpy are found.
"""

import argparse
import concurrent.futures
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import threading
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


class ExperimentError(Exception):
    """A problem with the experiment file, a run or its outputs; main() prints it and exits 2."""


# ---- the experiment file ----------------------------------------------------------------------------------------

def merge_patch(target, patch):
    """RFC 7386 JSON merge patch: objects merge recursively, null deletes, anything else replaces."""
    if not isinstance(patch, dict):
        return patch
    out = dict(target) if isinstance(target, dict) else {}
    for key, value in patch.items():
        if value is None:
            out.pop(key, None)
        else:
            out[key] = merge_patch(out.get(key), value)
    return out


def load_experiment(path):
    try:
        with open(path) as f:
            exp = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        raise ExperimentError(f"{path}: {e}")
    known = {"name", "description", "scenario", "overrides", "seed", "reps", "variants", "analyses", "paper"}
    unknown = sorted(set(exp) - known)
    if unknown:
        raise ExperimentError(f"{path}: unknown field {unknown[0]} (known fields: {', '.join(sorted(known))})")
    for field in ("name", "scenario", "variants"):
        if field not in exp:
            raise ExperimentError(f"{path}: missing field {field}")
    if not isinstance(exp["variants"], list) or not exp["variants"]:
        raise ExperimentError(f"{path}: variants: expected a non-empty array")
    names = set()
    for i, v in enumerate(exp["variants"]):
        if not isinstance(v, dict) or "name" not in v:
            raise ExperimentError(f"{path}: variants[{i}]: expected an object with a name")
        if v["name"] in names:
            raise ExperimentError(f"{path}: variants[{i}]: duplicate name {v['name']}")
        names.add(v["name"])
    scenario_path = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), exp["scenario"]))
    try:
        with open(scenario_path) as f:
            exp["_scenario"] = json.load(f)
        # Experiment-wide overrides (e.g. a shorter run) apply before each variant's own.
        exp["_scenario"] = merge_patch(exp["_scenario"], exp.get("overrides", {}))
    except (OSError, json.JSONDecodeError) as e:
        raise ExperimentError(f"{path}: scenario {scenario_path}: {e}")
    exp.setdefault("seed", 1)
    exp.setdefault("reps", 20)
    exp.setdefault("analyses", [])
    exp.setdefault("paper", {})
    return exp


# ---- running ----------------------------------------------------------------------------------------------------

def find_swarm(explicit):
    candidates = [explicit] if explicit else []
    candidates += [os.path.join(REPO, "build", "chain", "launcher", "swarm"), shutil.which("swarm")]
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    raise ExperimentError("cannot find the swarm binary (build it with scripts/build, or pass --swarm)")


def run_all(exp, out, reps, jobs, swarm, mode):
    os.makedirs(os.path.join(out, "scenarios"), exist_ok=True)
    todo = []
    for v in exp["variants"]:
        scenario = merge_patch(exp["_scenario"], v.get("overrides", {}))
        scenario["name"] = f"{exp['name']}-{v['name']}"
        spath = os.path.join(out, "scenarios", f"{v['name']}.json")
        with open(spath, "w") as f:
            json.dump(scenario, f, indent=2)
        for r in range(reps):
            rdir = os.path.join(out, "runs", v["name"], f"rep-{r:02d}")
            if not os.path.exists(os.path.join(rdir, "summary.json")):
                todo.append((v["name"], r, exp["seed"] + r, spath, rdir))
    total = len(exp["variants"]) * reps
    done = total - len(todo)
    failed = []
    lock = threading.Lock()
    started = time.monotonic()

    def progress():
        elapsed = time.monotonic() - started
        finished_now = done - (total - len(todo))
        eta = (elapsed / finished_now * (total - done)) if finished_now else float("nan")
        eta_text = f"{eta / 60:.1f} min" if math.isfinite(eta) else "?"
        sys.stderr.write(f"\r[{done}/{total}] runs done, {len(failed)} failed, {elapsed / 60:.1f} min, eta {eta_text}   ")
        sys.stderr.flush()

    def one(item):
        nonlocal done
        name, rep, seed, spath, rdir = item
        if os.path.isdir(rdir):
            shutil.rmtree(rdir)
        os.makedirs(os.path.dirname(rdir), exist_ok=True)
        log = rdir + ".log"
        with open(log, "w") as lf:
            rc = subprocess.call([swarm, "run", spath, "--seed", str(seed), "--out", rdir, "--mode", mode],
                                 stdout=lf, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        with lock:
            done += 1
            if rc != 0:
                failed.append(f"{name} rep {rep} (seed {seed}): exit {rc}, see {log}")
            progress()

    progress()
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        list(pool.map(one, todo))
    sys.stderr.write("\n")
    for f in failed:
        sys.stderr.write(f"failed: {f}\n")
    return failed


# ---- reading one run --------------------------------------------------------------------------------------------

def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def robot_types(scenario):
    robots = scenario.get("robots", {})
    ld, hd, mal = robots.get("low_drift", 10), robots.get("high_drift", 5), robots.get("malicious", 0)
    return ["low_drift"] * ld + ["high_drift"] * hd + ["malicious"] * mal


def robot_file(rdir, robot, table):
    """The CSV `table` (ticks, reports, rewards) of one robot, in either layout swarm run may use."""
    for candidate in (os.path.join(rdir, "robots", f"robot-{robot}", f"{table}.csv"),
                      os.path.join(rdir, f"robot-{robot}", f"{table}.csv"),
                      os.path.join(rdir, "metrics", f"robot-{robot}-{table}.csv"),
                      os.path.join(rdir, f"robot-{robot}-{table}.csv")):
        if os.path.exists(candidate):
            return candidate
    return None


def truth_landmarks(rdir):
    """Landmark lifetimes from the ground truth: a list of (id, index, x_m, y_m, placed_tick, removed_tick), plus
    the confirmation ticks the simulator recorded, the tick rate's time base (ms per tick) and the true robot
    positions {(tick, robot id): (x_m, y_m)} at the sampled ticks."""
    path = os.path.join(rdir, "truth.csv")
    if not os.path.exists(path):
        raise ExperimentError(f"{rdir}: no truth.csv")
    alive, lifetimes, confirmed, poses = {}, [], [], {}
    ms_per_tick = None
    for row in read_csv(path):
        tick = int(row["tick"])
        if ms_per_tick is None and tick > 0:
            ms_per_tick = int(row["time_ms"]) / tick
        rec = row["record"]
        if rec == "robot":
            poses[(tick, int(row["id"]))] = (float(row["x_m"]), float(row["y_m"]))
        if rec in ("landmark", "landmark_placed"):
            lid = int(row["id"])
            if lid not in alive:
                alive[lid] = [lid, int(row["index"]), float(row["x_m"]), float(row["y_m"]), tick, None]
        elif rec == "landmark_removed":
            lid = int(row["id"])
            if lid in alive:
                alive[lid][5] = tick
                lifetimes.append(tuple(alive.pop(lid)))
        elif rec == "landmark_confirmed":
            confirmed.append((tick, int(row["id"]), int(row["index"])))
    lifetimes += [tuple(v) for v in alive.values()]
    return lifetimes, confirmed, ms_per_tick or 100.0, poses


def chain_confirmations(summary, ticks_per_block):
    """LandmarkConfirmed of the chain as (tick, x_m, y_m, error_m or None), from summary.json's "confirmations"
    (the launcher's error is the distance to the true landmark it matched; None when it matched none)."""
    out = []
    for c in summary.get("confirmations", []):
        err = c.get("error_m")
        out.append((int(c["block"]) * ticks_per_block, float(c["x_m"]), float(c["y_m"]),
                    float(err) if err is not None and err >= 0 else None))
    return out


def nearest_error(lifetimes, tick, x, y):
    best = math.inf
    for (_lid, _k, lx, ly, placed, removed) in lifetimes:
        if placed <= tick and (removed is None or removed >= tick):
            best = min(best, math.hypot(lx - x, ly - y))
    return best


class Ticks:
    """One robot's ticks.csv, reduced to what the analyses read, as numpy columns: the tick, whether the robot was
    in Scout, its two Q-values, its balance and its pose error (EKF estimate against the simulator's sampled true
    position, NaN between samples). A 1200 s run of 15 robots has 180,000 tick rows: kept as one dict per row, the
    200 runs of fig12 outgrew 24 GB of memory; as columns their analysis peaks at 1.7 GB."""

    __slots__ = ("tick", "scout", "q_landmark", "q_free_space", "balance", "pose_error_m")

    def __init__(self, tick, scout, q_landmark, q_free_space, balance, pose_error_m):
        self.tick = np.asarray(tick, dtype=np.int64)
        self.scout = np.asarray(scout, dtype=bool)
        self.q_landmark = np.asarray(q_landmark, dtype=float)
        self.q_free_space = np.asarray(q_free_space, dtype=float)
        self.balance = np.asarray(balance, dtype=float)
        self.pose_error_m = np.asarray(pose_error_m, dtype=float)

    def __len__(self):
        return len(self.tick)

    @classmethod
    def from_rows(cls, rows, truth=lambda tick: None):
        """From ticks.csv rows (dicts of strings); truth(tick) is the true (x, y) at a sampled tick, else None."""
        rows = list(rows)
        header = list(rows[0].keys()) if rows else ["tick", "state", "q_landmark", "q_free_space"]
        return cls._parse(header, ([row.get(k, "nan") for k in header] for row in rows), truth, "ticks")

    @classmethod
    def from_csv(cls, path, truth):
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            if header is None:
                raise ExperimentError(f"{path}: empty")
            return cls._parse(header, reader, truth, path)

    @classmethod
    def _parse(cls, header, records, truth, where):
        missing = [k for k in ("tick", "state", "q_landmark", "q_free_space") if k not in header]
        if missing:
            raise ExperimentError(f"{where}: no column {missing[0]}")
        it, ist, iql, iqf = (header.index(k) for k in ("tick", "state", "q_landmark", "q_free_space"))
        ib = header.index("balance") if "balance" in header else None
        has_estimate = "est_x_m" in header and "est_y_m" in header
        ix = header.index("est_x_m") if has_estimate else None
        iy = header.index("est_y_m") if has_estimate else None
        tick, scout, ql, qf, bal, pe = [], [], [], [], [], []
        for line, rec in enumerate(records, start=2):
            try:
                t = int(rec[it])
                q = float(rec[iql]), float(rec[iqf])
                b = float(rec[ib]) if ib is not None else math.nan
                p = truth(t) if ix is not None else None
                e = math.hypot(float(rec[ix]) - p[0], float(rec[iy]) - p[1]) if p else math.nan
            except (IndexError, ValueError) as err:
                raise ExperimentError(f"{where}: row {line}: {err}")
            tick.append(t)
            scout.append(rec[ist] == "scout")
            ql.append(q[0])
            qf.append(q[1])
            bal.append(b)
            pe.append(e)
        return cls(tick, scout, ql, qf, bal, pe)


def load_run(rdir, scenario):
    try:
        with open(os.path.join(rdir, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        raise ExperimentError(f"{rdir}: {e}")
    run = {"dir": rdir, "summary": summary, "scenario": scenario, "types": robot_types(scenario)}
    run["lifetimes"], run["sim_confirmed"], run["ms_per_tick"], poses = truth_landmarks(rdir)
    run["ticks"], run["reports"], run["wmsr"] = {}, {}, {}
    for i in range(len(run["types"])):
        t = robot_file(rdir, i, "ticks")
        r = robot_file(rdir, i, "reports")
        w = robot_file(rdir, i, "wmsr")
        if w:
            run["wmsr"][i] = last_exchange(read_csv(w))
        if t:
            # The controller's frames carry no ground truth: its pose error is its EKF estimate against the
            # simulator's sampled true position.
            run["ticks"][i] = Ticks.from_csv(t, lambda tick, i=i: poses.get((tick, i)))
        if r:
            run["reports"][i] = read_csv(r)
    t = scenario.get("time", {})
    ticks_per_block = t.get("block_period_ms", 2000) * t.get("tick_rate_hz", 10) // 1000
    run["confirmations"] = chain_confirmations(summary, ticks_per_block)
    return run


# ---- metrics ----------------------------------------------------------------------------------------------------

def landmark_shares(counts):
    """{type: [landmark, free space]} counts -> {type: landmark share} (NaN without any choice)."""
    return {k: (v[0] / (v[0] + v[1]) if v[0] + v[1] else float("nan")) for k, v in counts.items()}


def stats_by_type(per_run):
    """[{type: value} per run] -> {type: stats over the runs}."""
    return {k: stats([p.get(k, float("nan")) for p in per_run]) for k in sorted({k for p in per_run for k in p})}


def task_selection(run, from_tick=0):
    """Per robot type: the share of its task choices that were landmark localization (first attempts only),
    counting reports made at or after from_tick."""
    counts = {}
    for i, rows in run["reports"].items():
        kind = run["types"][i]
        c = counts.setdefault(kind, [0, 0])
        for row in rows:
            if int(row.get("attempt", 0) or 0) > 0 or int(row["tick"]) < from_tick:
                continue
            c[0 if row.get("chosen_task", row["task"]) == "landmark" else 1] += 1
    return landmark_shares(counts)


def greedy_selection(run):
    """Per robot type: the share of its task choices (each Scout -> task transition of ticks.csv) at which the
    bandit's greedy arm, argmax Q at that tick, was landmark localization; ties are left out. This is the
    choice without epsilon's random picks (an epsilon-greedy robot follows it with probability 1 - epsilon / 2)."""
    counts = {}
    for i, t in run["ticks"].items():
        c = counts.setdefault(run["types"][i], [0, 0])
        choice = np.nonzero(t.scout[:-1] & ~t.scout[1:])[0]
        ql, qf = t.q_landmark[choice], t.q_free_space[choice]
        c[0] += int(np.count_nonzero(ql > qf))
        c[1] += int(np.count_nonzero(ql < qf))
    return landmark_shares(counts)


def series_by_type(run, column, every=50):
    """Mean of a tick column per robot type, sampled every `every` ticks: {type: (ticks, values)}."""
    out = {}
    for kind in sorted(set(run["types"])):
        ids = [i for i, k in enumerate(run["types"]) if k == kind and i in run["ticks"]]
        if not ids:
            continue
        n = min(len(run["ticks"][i]) for i in ids)
        m = np.array([getattr(run["ticks"][i], column)[:n:every] for i in ids])
        counts = np.isfinite(m).sum(axis=0)
        sums = np.where(np.isfinite(m), m, 0.0).sum(axis=0)
        values = np.divide(sums, counts, out=np.full(sums.shape, np.nan), where=counts > 0)
        out[kind] = (run["ticks"][ids[0]].tick[:n:every], values)
    return out


def consensus_errors(run):
    """Distance from each confirmed landmark to the nearest true landmark alive at that tick, in order. A run
    without a chain (the W-MSR baseline) has no confirmations: its errors are those of the honest robots'
    merged maps at their last exchange (wmsr_errors)."""
    if not run["summary"].get("confirmations") and run["wmsr"]:
        return wmsr_errors(run)
    return [e if e is not None else nearest_error(run["lifetimes"], t, x, y)
            for (t, x, y, e) in run["confirmations"]]


def landmark_reports(run):
    """Per robot type: its share of the run's landmark reports (first attempts) and the median distance of those
    reports from the nearest true landmark (NaN without any), what a cluster's centre is made of."""
    errors = {}
    for i, rows in run["reports"].items():
        e = errors.setdefault(run["types"][i], [])
        for row in rows:
            if row["task"] == "landmark" and int(row.get("attempt", 0) or 0) == 0:
                e.append(nearest_error(run["lifetimes"], int(row["tick"]), int(row["x_um"]) / 1e6, int(row["y_um"]) / 1e6))
    total = sum(len(e) for e in errors.values())
    share = {k: (len(e) / total if total else float("nan")) for k, e in errors.items()}
    return share, {k: (float(np.median(e)) if e else float("nan")) for k, e in errors.items()}


def wmsr_errors(run):
    """W-MSR baseline: for every non-malicious robot, the distance from each landmark of its merged map at its
    last exchange to the nearest true landmark, in robot order (run["wmsr"] holds only those rows: last_exchange)."""
    out = []
    for i, rows in sorted(run["wmsr"].items()):
        if run["types"][i] == "malicious":
            continue
        for r in rows:
            out.append(nearest_error(run["lifetimes"], int(r["tick"]), float(r["merged_x_m"]), float(r["merged_y_m"])))
    return out


def last_exchange(rows):
    """The rows of a robot's wmsr.csv at its last exchange (its merged map then); [] without any."""
    if not rows:
        return []
    last = max(int(r["tick"]) for r in rows)
    return [r for r in rows if int(r["tick"]) == last]


def discovery_times(run):
    """(time to discovery, time to confirmation) in seconds: the tick at which every initial landmark index has a
    landmark report within its visible range, and the tick at which every index was confirmed; NaN if never."""
    visible = run["scenario"].get("landmarks", {}).get("visible_range_m", 0.4)
    first = [lt for lt in run["lifetimes"] if lt[4] == 0]
    found = {}
    for rows in run["reports"].values():
        for row in rows:
            if row["task"] != "landmark":
                continue
            tick, x, y = int(row["tick"]), int(row["x_um"]) / 1e6, int(row["y_um"]) / 1e6
            for (lid, k, lx, ly, placed, removed) in first:
                if math.hypot(lx - x, ly - y) <= visible and (k not in found or tick < found[k]):
                    found[k] = tick
    conf = {}
    for (tick, _lid, k) in run["sim_confirmed"]:
        conf.setdefault(k, tick)
    s = run["ms_per_tick"] / 1000.0
    n = len(first)
    disc = max(found.values()) * s if len(found) == n and n else float("nan")
    confirm = max(conf.values()) * s if len(conf) >= n and n else float("nan")
    return disc, confirm


def final_balance_share(run, kind):
    """The final balance of robots of `kind` as a share of their initial balance (mean over those robots)."""
    shares = []
    for i, k in enumerate(run["types"]):
        t = run["ticks"].get(i)
        if k != kind or t is None:
            continue
        values = t.balance[np.isfinite(t.balance)]
        if values.size and values[0] > 0:
            shares.append(float(values[-1] / values[0]))
    return sum(shares) / len(shares) if shares else float("nan")


# ---- aggregation ------------------------------------------------------------------------------------------------

def nanmean(a):
    """np.nanmean(a), NaN without numpy's warning when a holds no number."""
    return float(np.nanmean(a)) if np.any(np.isfinite(a)) else float("nan")


def stats(values):
    v = np.array([x for x in values if math.isfinite(x)], dtype=float)
    if v.size == 0:
        return {"n": 0, "mean": float("nan"), "std": float("nan"), "p5": float("nan"), "p95": float("nan")}
    return {"n": int(v.size), "mean": float(v.mean()), "std": float(v.std(ddof=1)) if v.size > 1 else 0.0,
            "p5": float(np.percentile(v, 5)), "p95": float(np.percentile(v, 95))}


def finite(value):
    """`value` with every NaN or infinity replaced by null, so results.json is strict JSON."""
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [finite(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def analyse(exp, out, reps):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = {}
    total, loaded, start = len(exp["variants"]) * reps, 0, time.monotonic()
    for v in exp["variants"]:
        runs[v["name"]] = []
        scenario = merge_patch(exp["_scenario"], v.get("overrides", {}))
        for r in range(reps):
            rdir = os.path.join(out, "runs", v["name"], f"rep-{r:02d}")
            if os.path.exists(os.path.join(rdir, "summary.json")):
                runs[v["name"]].append(load_run(rdir, scenario))
            loaded += 1
            sys.stderr.write(f"\ranalysing: [{loaded}/{total}] runs read, {time.monotonic() - start:.0f} s   ")
            sys.stderr.flush()
    sys.stderr.write("\n")
    results = {"experiment": exp["name"], "reps": reps, "variants": {}}
    for name, rs in runs.items():
        res = {"runs": len(rs)}
        if "task_selection" in exp["analyses"]:
            res["landmark_choice_share"] = stats_by_type([task_selection(r) for r in rs])
            # After the first half of the run: the bandits have had time to learn.
            half = exp["_scenario"].get("time", {}).get("duration_ticks", 18000) // 2
            res["landmark_choice_share_second_half"] = stats_by_type([task_selection(r, half) for r in rs])
            res["landmark_greedy_share"] = stats_by_type([greedy_selection(r) for r in rs])
        if "consensus_error" in exp["analyses"]:
            after = exp["paper"].get("consensus_error", {}).get("after_confirmation", 10)
            errs = [consensus_errors(r) for r in rs]
            res["confirmations"] = stats([len(e) for e in errs])
            res["error_after_nth_m"] = stats([float(np.mean(e[after:])) if len(e) > after else float("nan")
                                              for e in errs])
            res["error_all_m"] = stats([float(np.mean(e)) if e else float("nan") for e in errs])
            if any(r["reports"] for r in rs):
                lr = [landmark_reports(r) for r in rs]
                res["landmark_report_share"] = stats_by_type([share for share, _ in lr])
                res["landmark_report_error_m"] = stats_by_type([err for _, err in lr])
        if "pose_error" in exp["analyses"]:
            res["pose_error_m"] = {k: stats([nanmean(np.concatenate([t.pose_error_m for i, t in r["ticks"].items()
                                                                      if r["types"][i] == k] or [np.array([])]))
                                             for r in rs])
                                   for k in sorted({t for r in rs for t in r["types"]})}
        if "balances" in exp["analyses"]:
            res["final_balance_share"] = {k: stats([final_balance_share(r, k) for r in rs])
                                          for k in sorted({t for r in rs for t in r["types"]})}
        if "discovery" in exp["analyses"]:
            times = [discovery_times(r) for r in rs]
            res["time_to_discovery_s"] = stats([t[0] for t in times])
            res["time_to_confirmation_s"] = stats([t[1] for t in times])
        results["variants"][name] = res
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(finite(results), f, indent=2, allow_nan=False)

    plots = []
    for column, label in (("q_landmark", "Q landmark localization"), ("q_free_space", "Q free space"),
                          ("balance", "balance (tokens)"), ("pose_error_m", "pose error (m)")):
        wanted = {"q_landmark": "q_values", "q_free_space": "q_values", "balance": "balances",
                  "pose_error_m": "pose_error"}[column]
        if wanted not in exp["analyses"]:
            continue
        fig, ax = plt.subplots(figsize=(7, 4))
        for name, rs in runs.items():
            per_type = {}
            for r in rs:
                for kind, (t, vals) in series_by_type(r, column).items():
                    per_type.setdefault(kind, []).append((t, vals))
            for kind, curves in sorted(per_type.items()):
                n = min(len(c[0]) for c in curves)
                if n == 0:
                    continue
                t = curves[0][0][:n] * exp["_scenario"].get("time", {}).get("tick_rate_hz", 10) ** -1
                m = np.array([c[1][:n] for c in curves])
                mean = np.nanmean(m, axis=0)
                lo, hi = np.nanpercentile(m, 5, axis=0), np.nanpercentile(m, 95, axis=0)
                ax.plot(t, mean, label=f"{name}-{kind}")
                ax.fill_between(t, lo, hi, alpha=0.2)
        ax.set_xlabel("simulated time (s)")
        ax.set_ylabel(label)
        ax.legend(fontsize=7)
        fig.tight_layout()
        png = f"{column}.png"
        fig.savefig(os.path.join(out, png), dpi=120)
        plt.close(fig)
        plots.append(png)
    if "consensus_error" in exp["analyses"]:
        fig, ax = plt.subplots(figsize=(7, 4))
        data = [[e for r in rs for e in consensus_errors(r)] for rs in runs.values()]
        ax.boxplot(data, labels=list(runs.keys()), showfliers=False)
        ax.set_ylabel("consensus error (m)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "consensus_error.png"), dpi=120)
        plt.close(fig)
        plots.append("consensus_error.png")
    if "discovery" in exp["analyses"]:
        fig, ax = plt.subplots(figsize=(7, 4))
        names = list(runs.keys())
        disc = [results["variants"][n]["time_to_discovery_s"]["mean"] for n in names]
        conf = [results["variants"][n]["time_to_confirmation_s"]["mean"] for n in names]
        x = np.arange(len(names))
        ax.bar(x - 0.2, disc, 0.4, label="discovery")
        ax.bar(x + 0.2, conf, 0.4, label="confirmation")
        ax.set_xticks(x, names)
        ax.set_ylabel("time (s)")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "discovery.png"), dpi=120)
        plt.close(fig)
        plots.append("discovery.png")
    write_report(exp, out, results, plots)
    return results


def fmt(s, scale=1.0, unit=""):
    if not s or s.get("n", 0) == 0:
        return "no data"
    return f"{s['mean'] * scale:.3g}{unit} ± {s['std'] * scale:.2g} (n={s['n']})"


def reduction(better, worse):
    """1 - better/worse of two stats' means, or None unless both have runs."""
    if not (better and worse and better.get("n") and worse.get("n")):
        return None
    return 1 - better["mean"] / worse["mean"]


# (results key, label, the paper's reduction in the experiment's "discovery" entry)
DISCOVERY_MEASURES = (("time_to_discovery_s", "discovery", "discovery_reduction"),
                      ("time_to_confirmation_s", "confirmation", "confirmation_reduction"))


def comparisons(exp, results):
    """Rows (what, paper, measured, verdict) for the report."""
    rows, v, paper = [], results["variants"], exp["paper"]
    ts = paper.get("task_selection")
    for key, when in (("landmark_choice_share", "whole run"), ("landmark_choice_share_second_half", "second half"),
                      ("landmark_greedy_share", "whole run, the greedy arm at each choice, as if epsilon were 0")):
        if not (ts and ts["variant"] in v and key in v[ts["variant"]]):
            continue
        share = v[ts["variant"]][key]
        ld, hd = share.get("low_drift"), share.get("high_drift")
        if ld:
            rows.append((f"low-drift robots choosing landmark localization ({ts['variant']}, {when})",
                         f"{ts['low_drift_landmark']:.1%}", fmt(ld, 100, "%"),
                         "agrees" if ld["mean"] >= 0.8 else "differs"))
        if hd:
            free = {**hd, "mean": 1 - hd["mean"]}
            rows.append((f"high-drift robots choosing free space ({ts['variant']}, {when})",
                         f"{ts['high_drift_free_space']:.1%}", fmt(free, 100, "%"),
                         "agrees" if free["mean"] >= 0.8 else "differs"))
    ce = paper.get("consensus_error")
    if ce and "better" in ce and ce["better"] in v and ce["worse"] in v:
        b, w = v[ce["better"]].get("error_after_nth_m"), v[ce["worse"]].get("error_after_nth_m")
        red = reduction(b, w)
        if red is not None:
            rows.append((f"error after the {ce['after_confirmation']}th confirmation, {ce['better']} vs {ce['worse']}",
                         f"{ce['reduction']:.1%} lower", f"{red:.1%} lower ({fmt(b, 100, ' cm')} vs {fmt(w, 100, ' cm')})",
                         "agrees" if red >= 0.2 else "differs"))
    if ce and "same" in ce:
        a, c = (v.get(n, {}).get("error_all_m") for n in ce["same"])
        if a and c and a["n"] and c["n"]:
            inside = c["p5"] <= a["mean"] <= c["p95"]
            rows.append(("error with the malicious robot vs without", "similar",
                         f"{fmt(a, 100, ' cm')} vs {fmt(c, 100, ' cm')}", "agrees" if inside else "differs"))
    md = paper.get("malicious_drain")
    if md and md["variant"] in v and "final_balance_share" in v[md["variant"]]:
        s = v[md["variant"]]["final_balance_share"].get("malicious")
        if s:
            rows.append(("malicious robot's final balance / initial", "depleted", fmt(s, 100, "%"),
                         "agrees" if s["mean"] < md["final_share_below"] else "differs"))
    d = paper.get("discovery")
    if d and d["better"] in v and d["worse"] in v:
        for key, label, target_key in DISCOVERY_MEASURES:
            b, w = v[d["better"]].get(key), v[d["worse"]].get(key)
            red, target = reduction(b, w), d[target_key]
            if red is not None:
                rows.append((f"time to {label}, {d['better']} vs {d['worse']}", f"{target:.1%} shorter",
                             f"{red:.1%} shorter ({fmt(b, 1, ' s')} vs {fmt(w, 1, ' s')})",
                             "agrees" if red > 0 else "differs"))
    pairs = paper.get("consensus_error_pairs")
    if pairs:
        for c in pairs["counts"]:
            b, w = v.get(pairs["better_prefix"] + c, {}), v.get(pairs["worse_prefix"] + c, {})
            b, w = b.get("error_all_m"), w.get("error_all_m")
            if b and w and b["n"] and w["n"]:
                rows.append((f"error with {c[:-1]} malicious, H vs W-MSR", "H lower",
                             f"{fmt(b, 100, ' cm')} vs {fmt(w, 100, ' cm')}",
                             "agrees" if b["mean"] < w["mean"] else "differs"))
    return rows


def task_choice_note(exp, results):
    """Why the task shares differ from the paper's: its figures exceed what epsilon-greedy allows."""
    ts = exp["paper"].get("task_selection")
    share = results["variants"].get(ts["variant"], {}).get("landmark_choice_share") if ts else None
    if not share:
        return []
    epsilon = exp["_scenario"].get("controller", {}).get("epsilon", 0.3)
    bound = 1 - epsilon / 2
    ld, hd = share.get("low_drift"), share.get("high_drift")
    measured = []
    if ld:
        measured.append(f"low-drift robots {ld['mean']:.1%} landmark localization")
    if hd:
        measured.append(f"high-drift robots {1 - hd['mean']:.1%} free space")
    paper = (ts["low_drift_landmark"], ts["high_drift_free_space"])
    if not measured or max(paper) <= bound:
        return []
    return [f"Task choice: the paper's {paper[0]:.1%} and {paper[1]:.1%} lie above {bound:.0%}, the most an "
            f"epsilon-greedy robot with epsilon = {epsilon:g} (paper V-A) can give its greedy arm when exploring "
            "picks either task with probability 1/2. So the paper cannot be counting what is counted here, every "
            f"task choice (the first attempt of each report): {' and '.join(measured)}. "
            "The rows 'as if epsilon were 0' count the arm with the larger Q at each choice."]


def error_note(exp, results):
    """An error reduction well above the paper's, with who made the landmark reports and how far off they were."""
    ce, v = exp["paper"].get("consensus_error"), results["variants"]
    if not (ce and "better" in ce and ce["better"] in v and ce["worse"] in v):
        return []
    b, w = v[ce["better"]], v[ce["worse"]]
    red = reduction(b.get("error_after_nth_m"), w.get("error_after_nth_m"))
    share, err = b.get("landmark_report_share", {}), b.get("landmark_report_error_m", {})
    wshare = w.get("landmark_report_share", {})
    if red is None or red <= ce["reduction"] + 0.1 or not all(k in d for d in (share, err, wshare)
                                                               for k in ("low_drift", "high_drift")):
        return []
    return [f"Error: {red:.1%} lower, against the paper's {ce['reduction']:.1%}. A cluster's centre is the "
            "deposit-weighted mean of its reports (eq. 5). Here a high-drift robot's landmark report lies "
            f"{1000 * err['high_drift']['mean']:.2g} mm from the landmark (median, mean over runs), a "
            f"low-drift robot's {1000 * err['low_drift']['mean']:.2g} mm, and high-drift robots make "
            f"{wshare['high_drift']['mean']:.0%} of the landmark reports under {ce['worse']} against "
            f"{share['high_drift']['mean']:.0%} under {ce['better']}. The paper gives neither its robots' "
            "report errors nor these shares, so the size of the gain cannot be checked against it."]


def discovery_note(exp, results):
    """A navigation gain well above the paper's: its size rests on arena parameters the paper does not give."""
    d, v = exp["paper"].get("discovery"), results["variants"]
    if not (d and d["better"] in v and d["worse"] in v):
        return []
    larger = []
    for key, label, target_key in DISCOVERY_MEASURES:
        red, target = reduction(v[d["better"]].get(key), v[d["worse"]].get(key)), d[target_key]
        if red is not None and red > target + 0.05:
            larger.append(f"{label} {red:.1%} sooner against the paper's {target:.1%}")
    if not larger:
        return []
    return [f"{d['better']} against {d['worse']}: {' and '.join(larger)}. How much sooner a search finds and "
            "confirms the landmarks than the baseline depends on the arena's size and layout, the robots' speeds "
            "and the random walk's turns, which the paper does not give (this experiment's scenario file has "
            "ours), so the size of the gain cannot be checked against it; its direction can."]


def left_out_notes(results):
    """Variants whose times or errors are means over only some of their runs."""
    notes = []
    for name, res in results["variants"].items():
        for key, label in (("time_to_discovery_s", "discovered"), ("time_to_confirmation_s", "confirmed")):
            n = res.get(key, {}).get("n")
            if n is not None and n < res["runs"]:
                notes.append(f"{name}: all landmarks {label} in {n} of {res['runs']} runs; its time is the mean of "
                             "those runs, so it leaves out the slowest.")
        n = res.get("error_all_m", {}).get("n")
        if n is not None and n < res["runs"]:
            notes.append(f"{name}: {n} of {res['runs']} runs ended with a landmark to measure (confirmed on chain, or "
                         "merged by W-MSR); its error is the mean over those.")
    return notes


def differences(exp, results):
    """Sentences for the report on where a measured figure differs from the paper's in size, and why, and on
    what a figure leaves out."""
    return (task_choice_note(exp, results) + error_note(exp, results) + discovery_note(exp, results)
            + left_out_notes(results))


def write_report(exp, out, results, plots):
    lines = [f"# Experiment {exp['name']}", "", exp.get("description", ""), "",
             f"{results['reps']} repetitions per variant; figures are mean ± standard deviation over repetitions.", "",
             "| measure | paper | measured | |", "|---|---|---|---|"]
    rows = comparisons(exp, results)
    for r in rows:
        lines.append(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} |")
    if not rows:
        lines.append("| (no comparable figures: see results.json) | | | |")
    notes = differences(exp, results)
    if notes:
        lines += ["", "## Where it differs from the paper, and what a figure leaves out", ""] + [f"- {n}" for n in notes]
    lines += ["", "## Per variant", ""]
    for name, res in results["variants"].items():
        lines.append(f"- **{name}** ({res['runs']} runs): " + json.dumps({k: v for k, v in res.items() if k != "runs"}))
    lines += [""] + [f"![{p}]({p})" for p in plots] + [""]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines))


def main(argv):
    ap = argparse.ArgumentParser(prog="swarm experiment", description=__doc__.split("\n\n")[0])
    ap.add_argument("experiment", help="experiment JSON (scenarios/experiments/*.json)")
    ap.add_argument("--reps", type=int, help="repetitions per variant (default: the file's reps)")
    ap.add_argument("--jobs", type=int, default=2, help="runs in parallel (default 2)")
    ap.add_argument("--out", help="output directory (default out/experiments/NAME)")
    ap.add_argument("--swarm", help="the swarm binary (default build/chain/launcher/swarm)")
    ap.add_argument("--mode", default="lockstep", choices=["lockstep", "realtime"])
    ap.add_argument("--analyse-only", action="store_true", help="do not run; analyse the runs already in --out")
    ap.add_argument("--variants", help="comma-separated variant names to run and analyse (default: all)")
    args = ap.parse_args(argv)
    try:
        exp = load_experiment(args.experiment)
        if args.variants:
            wanted = [v for v in args.variants.split(",") if v]
            names = [v["name"] for v in exp["variants"]]
            unknown = [w for w in wanted if w not in names]
            if unknown:
                raise ExperimentError(f"--variants: unknown variant {unknown[0]} (this experiment has: {', '.join(names)})")
            exp["variants"] = [v for v in exp["variants"] if v["name"] in wanted]
        reps = args.reps if args.reps else exp["reps"]
        if reps < 1:
            raise ExperimentError("--reps must be at least 1")
        out = args.out or os.path.join("out", "experiments", exp["name"])
        failed = []
        if not args.analyse_only:
            failed = run_all(exp, out, reps, args.jobs, find_swarm(args.swarm), args.mode)
        analyse(exp, out, reps)
        print(f"report: {os.path.join(out, 'report.md')}")
        return 1 if failed else 0
    except ExperimentError as e:
        sys.stderr.write(f"error: {e}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("\ninterrupted\n")
        return 130


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
