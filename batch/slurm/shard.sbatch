#!/usr/bin/env bash
# One shard of a nurbs-sweep (submitted by batch/slurm/nurbs-sweep as an array job): the sweep's
# command with --shard K/N, K from SLURM_ARRAY_TASK_ID, threads from SLURM_CPUS_PER_TASK, its
# result in DIR/shards/shard-K.json (written whole at the end, or not at all).
set -uo pipefail
dir=${NURBS_SWEEP_DIR:?"shard.sbatch runs under nurbs-sweep (NURBS_SWEEP_DIR)"}
# shellcheck source=sweep-settings.sh
source "${NURBS_SWEEP_HOME:?"shard.sbatch runs under nurbs-sweep (NURBS_SWEEP_HOME)"}/sweep-settings.sh"
read_sweep_settings "$dir"
read_sweep_command "$dir"
require_own_sweep "$dir"
k=${SLURM_ARRAY_TASK_ID:?"shard.sbatch runs as an array task"}
echo "nurbs-sweep: shard $k/$shards started at $(date +%s.%N) on $(hostname -s), job ${SLURM_JOB_ID:-?}"
"$bin/${cmd[0]}" "${cmd[@]:1}" --shard "$k/$shards" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet \
  --json "$dir/shards/shard-$k.json"
rc=$?
echo "nurbs-sweep: shard $k/$shards ended at $(date +%s.%N) with exit code $rc"
# 0 every case passed, 1 some failed: both wrote the result the merge reads. Anything else
# (bad input, a crash, a kill) wrote none, and the merge names the shard as missing.
[ "$rc" -le 1 ] && exit 0
exit "$rc"
