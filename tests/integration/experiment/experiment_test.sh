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
