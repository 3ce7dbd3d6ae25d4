#!/usr/bin/env bash
# The merge after a nurbs-sweep's shards (afterany: it runs even when a shard died, so that a
# missing shard is named instead of a merge that never starts): nurbs-merge over the results
# present, DIR/merged.json, its line in DIR/merge.out and its exit code in DIR/merge.rc.
set -uo pipefail
dir=${NURBS_SWEEP_DIR:?"merge.sbatch runs under nurbs-sweep (NURBS_SWEEP_DIR)"}
# shellcheck source=sweep-settings.sh
source "${NURBS_SWEEP_HOME:?"merge.sbatch runs under nurbs-sweep (NURBS_SWEEP_HOME)"}/sweep-settings.sh"
read_sweep_settings "$dir"
require_own_sweep "$dir"
files=()
for ((k = 0; k < shards; k++)); do
  [ -f "$dir/shards/shard-$k.json" ] && files+=("$dir/shards/shard-$k.json")
done
if [ ${#files[@]} -eq 0 ]; then
  echo "nurbs-merge: none of the $shards shards wrote a result (see $dir/logs)" > "$dir/merge.out"
  rc=2
else
  "$bin/nurbs-merge" "${files[@]}" --json "$dir/merged.json" > "$dir/merge.out" 2>&1
  rc=$?
fi
echo "$rc" > "$dir/merge.rc.tmp" && mv "$dir/merge.rc.tmp" "$dir/merge.rc"
cat "$dir/merge.out"
exit "$rc"
