# What the Monte Carlo is: both Jobs read it, so the shards and the merge agree on it.
# SHARDS must equal the shard Job's `completions`. RUNS is the whole Monte Carlo's; shard i
# flies runs i*RUNS/SHARDS .. (i+1)*RUNS/SHARDS - 1 (deploy/montecarlo-shards.sh).
# REPORTS is a folder of its own per Monte Carlo on the shared volume: the merge refuses
# shards of different Monte Carlos, but a folder per run keeps an old report from being in
# the way.
apiVersion: v1
kind: ConfigMap
metadata:
  name: drm1-montecarlo
  labels:
    app.kubernetes.io/name: drm1-montecarlo
data:
  SHARDS: "10"
  RUNS: "1000"
  SEED: "1"
  SCENARIO: scenarios/deorbit-autopilot.scn
  VESSEL: cargo_lander1
  # One shard a pod, two threads a pod (the pods ask for two CPUs).
  THREADS: "2"
  REPORTS: /reports/tutorial-seed1
