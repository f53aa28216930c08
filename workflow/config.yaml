# The workflow's settings (docs/workflow.md). Any of them can be replaced on
# the command line, e.g.
#   snakemake --cores 4 --config sessions=data/sessions out=runs/workflow
#   snakemake --cores 4 --config 'sweep={scenario: data/scenarios/bend_formation.json}'

# The octoarm executable; null: build/octoarm of this checkout.
octoarm: null

# A session folder, a folder of session folders, or a glob of either (a list
# of them too); sessions are named by their folder, as `octoarm run` names them.
sessions: data/sessions
# The output folder: one sub-folder per session, index.html, sweep.csv.
out: runs/workflow
# --set overrides of each session's scenario (as `octoarm run --set`).
set: []

# Fields to fit to each session's video instead of simulating its scenario
# (as `octoarm run --fit`), e.g. control.mu_tilde,target.position; null: no fit.
fit: null
# More options of `octoarm fit`, e.g. "--starts 4 --bound control.mu_tilde=5,80".
fit_options: ""

# Threads of each rule's job (a fit and a sweep batch use them; the others run on one).
threads:
  track: 1
  reconstruct: 1
  simulate: 1
  compare: 1
  fit: 2
  sweep: 2

sweep:
  # A scenario file to simulate over `grid`; null: no sweep.
  scenario: null
  # Field: values, as `octoarm sweep --sweep` takes them ("20,40", "10:60:5",
  # "[0.1,0.08];[0.12,0.06]") or a YAML list ([20, 40], [[0.1, 0.08], [0.12, 0.06]]).
  # The grid is every combination, the first field varying slowest.
  grid: {}
  # --set overrides of the sweep's scenario.
  set: []
  # Points per job: a number, or auto (enough simulated time per job to
  # outweigh a job's overhead, below).
  batch: auto
  # Wall seconds per simulated second of one point (docs/workflow.md, "Batches").
  seconds_per_simulated_second: 0.015
  # A job's start-up cost in seconds, on this machine and under a cluster's scheduler.
  job_overhead:
    local: 0.1
    cluster: 30
  # The summary figure index.html plots over the first swept field.
  figure: final_distance_to_target
