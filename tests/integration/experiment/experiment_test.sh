#!/usr/bin/env bash
# swarm experiment end to end on the tiny scenario: 2 variants x 1 repetition run as real swarms, then
# results.json, the plots and report.md; an experiment file with an unknown field exits 2 naming it.
set -euo pipefail
swarm="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="$(mktemp -d /tmp/swarm-experiment-test.XXXXXX)"
trap 'rm -rf "$out"' EXIT

"$swarm" experiment "$here/tiny_experiment.json" --reps 1 --jobs 2 --out "$out/exp" > "$out/stdout" 2> "$out/stderr" || {
    echo "swarm experiment failed"; cat "$out/stderr"; ls "$out/exp/runs"/* || true
    for f in "$out"/exp/runs/*/*.log; do echo "== $f"; tail -20 "$f"; done
    exit 1
}
for f in results.json report.md q_landmark.png balance.png pose_error_m.png consensus_error.png discovery.png \
         runs/H/rep-00/summary.json runs/M/rep-00/summary.json; do
    [[ -s "$out/exp/$f" ]] || { echo "missing $f"; exit 1; }
done
/usr/bin/python3 - "$out/exp/results.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["experiment"] == "tiny", r
for v in ("H", "M"):
    res = r["variants"][v]
    assert res["runs"] == 1, (v, res)
    assert res["confirmations"]["n"] == 1, (v, res)
    assert "low_drift" in res["final_balance_share"], (v, res)
    pe = res["pose_error_m"]["low_drift"]
    assert pe["n"] == 1 and 0 <= pe["mean"] < 1.0, (v, pe)
print("results ok")
PY
grep -q '^| measure | paper | measured |' "$out/exp/report.md" || { echo "report.md has no comparison table"; exit 1; }
grep -q '^## Where it differs from the paper, and what a figure leaves out' "$out/exp/report.md" || { echo "report.md does not say where it differs"; exit 1; }

# The greedy-arm share: a choice counts for the arm with the larger Q on the last Scout tick before it; ties
# are left out.
/usr/bin/python3 - "$here/../../../scripts/experiment.py" <<'PY'
import importlib.util, sys
spec = importlib.util.spec_from_file_location("experiment", sys.argv[1])
m = importlib.util.module_from_spec(spec)
spec.loader.exec_module(m)
def table(rows):
    return m.Ticks.from_rows({"tick": str(t), "state": s, "q_landmark": str(ql), "q_free_space": str(qf)}
                             for t, (s, ql, qf) in enumerate(rows))
def row(state, ql, qf):
    return (state, ql, qf)
ld = [row("scout", 1, 0), row("landmark_localization", 1, 0), row("report", 1, 0),
      row("scout", 2, 3), row("free_space_exploration", 2, 3),
      row("scout", 4, 3), row("scout", 4, 3), row("free_space_exploration", 4, 3),  # a random pick: still greedy L
      row("scout", 5, 5), row("landmark_localization", 5, 5)]                        # a tie: left out
hd = [row("scout", -1, 2), row("landmark_localization", -1, 2)]
got = m.greedy_selection({"ticks": {0: table(ld), 1: table(hd)}, "types": ["low_drift", "high_drift"]})
assert abs(got["low_drift"] - 2 / 3) < 1e-12 and got["high_drift"] == 0.0, got
print("greedy share ok")

# A truncated ticks.csv is an error that names the file and the row.
import os, tempfile
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "ticks.csv")
    with open(path, "w") as f:
        f.write("tick,state,q_landmark,q_free_space,balance\n0,scout,15,15,100\n1,sco")
    try:
        m.Ticks.from_csv(path, lambda tick: None)
        raise AssertionError("truncated ticks.csv accepted")
    except m.ExperimentError as e:
        assert path in str(e) and "row 3" in str(e), e
    with open(path, "w") as f:
        f.write("tick,state,q_landmark,q_free_space,balance\n0,scout,15,15,100\n1,report,15,9.5,90\n")
    t = m.Ticks.from_csv(path, lambda tick: None)
    assert len(t) == 2 and list(t.scout) == [True, False] and t.q_free_space[1] == 9.5 and t.balance[1] == 90, t
print("ticks table ok")

# Landmark reports per type: share of the run's landmark reports and median distance to the nearest landmark.
def rep(task, x_um, attempt=0):
    return {"tick": "5", "task": task, "chosen_task": task, "attempt": str(attempt), "x_um": str(x_um), "y_um": "0"}
run = {"types": ["low_drift", "high_drift"], "lifetimes": [(0, 0, 0.0, 0.0, 0, None)],
       "reports": {0: [rep("landmark", 1000), rep("landmark", 3000), rep("free_space", 500000)],
                   1: [rep("landmark", 8000), rep("landmark", 9000, attempt=1)]}}
share, err = m.landmark_reports(run)
assert abs(share["low_drift"] - 2 / 3) < 1e-12 and abs(share["high_drift"] - 1 / 3) < 1e-12, share
assert abs(err["low_drift"] - 0.002) < 1e-12 and abs(err["high_drift"] - 0.008) < 1e-12, err
print("landmark reports ok")

# The report explains a task share the paper gives above epsilon-greedy's bound, and not one below it.
def exp_with(paper_share):
    return {"_scenario": {"controller": {"epsilon": 0.3}},
            "paper": {"task_selection": {"variant": "H", "low_drift_landmark": paper_share,
                                         "high_drift_free_space": paper_share}}}
res = {"variants": {"H": {"landmark_choice_share": {"low_drift": {"mean": 0.81}, "high_drift": {"mean": 0.2}}}}}
notes = m.differences(exp_with(0.895), res)
assert len(notes) == 1 and "above 85%" in notes[0] and "81.0%" in notes[0] and "80.0% free space" in notes[0], notes
assert m.differences(exp_with(0.8), res) == [], m.differences(exp_with(0.8), res)
# ... and an error reduction well above the paper's with who made the landmark reports and how far off they were.
ce_exp = {"_scenario": {}, "paper": {"consensus_error": {"better": "H", "worse": "M", "reduction": 0.327}}}
def variant(err, hd_share):
    return {"error_after_nth_m": {"n": 20, "mean": err},
            "landmark_report_share": {"low_drift": {"mean": 1 - hd_share}, "high_drift": {"mean": hd_share}},
            "landmark_report_error_m": {"low_drift": {"mean": 0.0005}, "high_drift": {"mean": 0.007}}}
notes = m.differences(ce_exp, {"variants": {"H": variant(0.0005, 0.08), "M": variant(0.002, 0.33)}})
assert len(notes) == 1 and "75.0% lower" in notes[0] and "7 mm" in notes[0] and "33% of the landmark reports under M" in notes[0], notes
assert m.differences(ce_exp, {"variants": {"H": variant(0.0013, 0.08), "M": variant(0.002, 0.33)}}) == []
# ... a navigation gain well above the paper's, and variants whose times or errors leave runs out.
d_exp = {"_scenario": {}, "paper": {"discovery": {"better": "grf", "worse": "random", "discovery_reduction": 0.313,
                                                  "confirmation_reduction": 0.232}}}
def timed(disc, conf, n_conf, runs=20):
    return {"runs": runs, "time_to_discovery_s": {"n": runs, "mean": disc},
            "time_to_confirmation_s": {"n": n_conf, "mean": conf}, "error_all_m": {"n": runs, "mean": 0.001}}
notes = m.differences(d_exp, {"variants": {"grf": timed(108, 153, 20), "random": timed(182, 220, 20)}})
assert len(notes) == 1 and "discovery 40.7% sooner" in notes[0] and "confirmation 30.5% sooner" in notes[0], notes
notes = m.differences(d_exp, {"variants": {"grf": timed(170, 210, 20), "random": timed(182, 220, 20),
                                           "grf-3m": {**timed(500, 600, 9), "error_all_m": {"n": 15}}}})
assert notes == ["grf-3m: all landmarks confirmed in 9 of 20 runs; its time is the mean of those runs, so it leaves "
                 "out the slowest.", "grf-3m: 15 of 20 runs ended with a landmark to measure (confirmed on chain, or "
                 "merged by W-MSR); its error is the mean over those."], notes
print("differences ok")
PY

# Resuming: a second call finds every summary.json and runs nothing.
"$swarm" experiment "$here/tiny_experiment.json" --reps 1 --out "$out/exp" 2> "$out/stderr2" > /dev/null
grep -q '\[2/2\] runs done' "$out/stderr2" || { echo "resume did not skip the finished runs"; cat "$out/stderr2"; exit 1; }

# A bad experiment file names the field and exits 2.
printf '{"name": "x", "scenario": "%s", "variants": [{"name": "a"}], "repz": 3}\n' "$here/../../../scenarios/tiny.json" > "$out/bad.json"
set +e
"$swarm" experiment "$out/bad.json" --out "$out/bad" 2> "$out/bad.err" > /dev/null
rc=$?
set -e
[[ $rc -eq 2 ]] || { echo "bad experiment: exit $rc, expected 2"; exit 1; }
grep -q 'unknown field repz' "$out/bad.err" || { echo "bad experiment: message does not name the field"; cat "$out/bad.err"; exit 1; }
echo "ok"
