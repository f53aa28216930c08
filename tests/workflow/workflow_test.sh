#!/usr/bin/env bash
# The Snakemake workflow (workflow/Snakefile) on two sample sessions, a
# photograph and a 2x2 sweep, on 2 cores: its files equal `octoarm run`'s (but for timing fields)
# and a single-process `octoarm sweep`'s, a second invocation has nothing to
# do, a fit is planned per session, and the Slurm profile passes a dry run.
# Usage: workflow_test.sh OCTOARM SOURCE_DIR WORK_DIR. Exit 77 (skipped)
# when snakemake is not installed.
set -euo pipefail
octoarm="$1" root="$2" work="$3"
if ! command -v snakemake >/dev/null 2>&1; then
  echo "skipped: snakemake is not installed (scripts/install-deps installs it)"
  exit 77
fi
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
rm -rf "$work"
mkdir -p "$work/sessions"
cp -r "$root/data/sessions/clean" "$root/data/sessions/reaching" "$work/sessions/"
# A single photograph has no bend speed: reconstructed, not compared (the checkpoint's other branch).
mkdir "$work/sessions/photo"
cp "$root/data/sessions/dlc_sequence/frames/frame_00010.png" "$work/sessions/photo/arm.png"
python3 - "$root/data/sessions/dlc_sequence" "$work/sessions/photo" <<'PY'
import json, os, sys
source, photo = sys.argv[1:]
with open(os.path.join(source, "session.json")) as f:
    session = json.load(f)
session.update(video="arm.png", simulation=os.path.join(source, "scenario.json"))
for key in ("markers", "marker_arclengths"):
    session.pop(key)
with open(os.path.join(photo, "session.json"), "w") as f:
    json.dump(session, f)
PY
cd "$work"  # Snakemake's .snakemake/ goes here, not into the sources
smk=(snakemake -s "$root/workflow/Snakefile" --directory "$work")
sessions=(octoarm="$octoarm" sessions="$work/sessions" out="$work/wf")
# A short sweep: 2 gains x 2 targets, 0.5 s each, two points per job.
sweep="sweep={scenario: $root/data/scenarios/bend_formation.json, set: [time.duration=0.5], batch: 2,
  grid: {control.mu_tilde: '20,40', target.position: '[0.1,0.08];[0.12,0.06]'}}"

echo "== octoarm run"
"$octoarm" run "$work/sessions" --out "$work/run" --jobs 2 --quiet >"$work/run.log" 2>&1 || {
  cat "$work/run.log"
  fail "octoarm run failed"
}

echo "== the workflow, sessions only"
"${smk[@]}" --cores 2 --quiet --config "${sessions[@]}" >"$work/first.log" 2>&1 || {
  cat "$work/first.log"
  fail "the workflow failed"
}
python3 "$root/tests/workflow/compare_outputs.py" "$work/run" "$work/wf" ||
  fail "the workflow's files differ from octoarm run's"

echo "== a second invocation"
"${smk[@]}" --cores 2 -n --config "${sessions[@]}" >"$work/second.log" 2>&1 || {
  cat "$work/second.log"
  fail "the dry run failed"
}
grep -q "Nothing to be done" "$work/second.log" || {
  cat "$work/second.log"
  fail "a second invocation has jobs to run"
}

echo "== the sweep"
"${smk[@]}" --cores 2 --quiet --config "${sessions[@]}" "$sweep" >"$work/sweep.log" 2>&1 || {
  cat "$work/sweep.log"
  fail "the workflow with a sweep failed"
}
ls "$work/wf/sweep" | grep -qx points_2_4 || fail "expected batches points_0_2 and points_2_4, got: $(ls "$work/wf/sweep")"
"$octoarm" sweep "$root/data/scenarios/bend_formation.json" --set time.duration=0.5 --sweep control.mu_tilde=20,40 \
  --sweep 'target.position=[0.1,0.08];[0.12,0.06]' --jobs 1 --out "$work/sweep_single" --quiet >/dev/null
cmp "$work/sweep_single/sweep.csv" "$work/wf/sweep.csv" || fail "sweep.csv differs from one octoarm sweep's"
head -1 "$work/wf/sweep.csv" | grep -q '^control.mu_tilde,target.position\[0\],target.position\[1\],diverged,' ||
  fail "sweep.csv's header: $(head -1 "$work/wf/sweep.csv")"
[ "$(sed -n 3p "$work/wf/sweep.csv" | cut -d, -f1-3)" = "20,0.12,0.06" ] ||
  fail "the second point is mu 20 at (0.12, 0.06), got: $(sed -n 3p "$work/wf/sweep.csv")"
[ "$(wc -l <"$work/wf/sweep.csv")" -eq 5 ] || fail "sweep.csv: a header and 4 points expected"
grep -q "<h2>Sweep</h2>" "$work/wf/index.html" || fail "index.html has no sweep section"
grep -q "not compared: the video has no bend speed" "$work/wf/index.html" || fail "index.html lost the photograph"
[ ! -e "$work/wf/photo/simulation.json" ] || fail "a session without a bend speed was simulated"
grep -q 'href="clean/report.html"' "$work/wf/index.html" || fail "index.html lost its sessions"
"${smk[@]}" --cores 2 -n --config "${sessions[@]}" "$sweep" >"$work/third.log" 2>&1
grep -q "Nothing to be done" "$work/third.log" || {
  cat "$work/third.log"
  fail "a second invocation with the sweep has jobs to run"
}

echo "== a fit per session, planned"
"${smk[@]}" --cores 2 -n --config "${sessions[@]}" fit=control.mu_tilde >"$work/fit.log" 2>&1 || {
  cat "$work/fit.log"
  fail "the fit's dry run failed"
}
grep -Eq "^fit +2 " "$work/fit.log" || {
  cat "$work/fit.log"
  fail "expected 2 fit jobs"
}

echo "== the Slurm profile, dry run"
# Snakemake 7.21's Slurm executor is not started by a dry run: no sbatch
# needed. A dry run caps threads at --cores (1 unless given).
"${smk[@]}" --profile "$root/workflow/profiles/slurm" -n --cores 16 --config octoarm="$octoarm" sessions="$work/sessions" \
  out="$work/slurm" "$sweep" >"$work/slurm.log" 2>&1 || {
  cat "$work/slurm.log"
  fail "the Slurm profile's dry run failed"
}
grep -Eq "^track +3 " "$work/slurm.log" || {
  cat "$work/slurm.log"
  fail "the Slurm dry run plans no track job per session (3)"
}
grep -q -- "--points 0:2 --jobs 4 " "$work/slurm.log" || fail "the profile's set-threads: a sweep batch on 4 threads"
grep -A8 "^rule track:" "$work/slurm.log" | grep -q "mem_mb=2000,.* runtime=30" ||
  fail "the profile's set-resources: track with 2000 MB for 30 minutes"
echo "workflow: all checks passed"
