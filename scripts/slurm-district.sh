#!/usr/bin/env bash
# An example: a district (or a city) on a Slurm cluster. Submits a job array of N shards
# (task K runs `semanticmesh run --shard K/N`) and a merge job that starts once every task
# has ended; OUT/merged is then what one `semanticmesh run` would have written.
#
#   scripts/slurm-district.sh TILES FOOTPRINTS PLACEMENTS OUT [SHARDS]
#
# A template, to adapt (it is not run by the tests):
# - Paths: the inputs, OUT and the program must be on a file system every node sees, under
#   the same names (the shards compare their inputs by path).
# - Resources: THREADS cores per shard (--cpus-per-task, and `run --threads`); MEMORY per
#   shard (memory follows the buildings in flight, not the district: a few hundred MB);
#   TIME per shard; PARTITION and ACCOUNT as your site wants them (empty: the defaults).
# - SHARDS: more shards than nodes is fine (Slurm queues them); BLOCK_TILES tiles per block
#   (a shard takes consecutive blocks; buildings across a block border are done by one
#   shard, which reads the tiles it needs from the next block).
# - A task that fails or is killed: resubmit it alone (`sbatch --array=K ...` with the same
#   command, which --resume makes finish what the killed one left) and run the merge job
#   again; merge names any shard that is missing or did not finish.
# - Other schedulers: only the #SBATCH-style options and $SLURM_ARRAY_TASK_ID are Slurm's.
#   Kubernetes indexed jobs give $JOB_COMPLETION_INDEX; GNU parallel:
#     parallel semanticmesh run ARGS --shard {}/8 --out OUT/shard-{} ::: $(seq 0 7)
#     semanticmesh merge OUT/shard-* --out OUT/merged
set -euo pipefail

if (($# < 4)); then
  sed -n '2,6p' "$0" >&2
  exit 2
fi
tiles=$1 footprints=$2 placements=$3 out=$4 shards=${5:-8}
bin=${SEMANTICMESH:-$(cd "$(dirname "$0")/.." && pwd)/build/bin/semanticmesh}
threads=${THREADS:-8}
memory=${MEMORY:-4G}
time_limit=${TIME:-12:00:00}
block_tiles=${BLOCK_TILES:-16}
formats=${FORMATS:-obj,glb,3dtiles}

site=()
[ -n "${PARTITION:-}" ] && site+=(--partition="$PARTITION")
[ -n "${ACCOUNT:-}" ] && site+=(--account="$ACCOUNT")

mkdir -p "$out/logs"
quote() { printf '%q ' "$@"; }

# The shards: task K of the array runs shard K/N into OUT/shard-K. Every shard takes the
# same options (merge checks); --resume lets a requeued task finish what its first try
# left, and is harmless on a fresh folder.
run=$(quote "$bin" run --tiles "$tiles" --footprints "$footprints" --placements "$placements" \
  --formats "$formats" --threads "$threads" --block-tiles "$block_tiles" --resume)
array=$(sbatch --parsable "${site[@]}" --job-name=district-shard --array="0-$((shards - 1))" \
  --cpus-per-task="$threads" --mem="$memory" --time="$time_limit" \
  --output="$out/logs/shard-%a.log" \
  --wrap="$run --shard \$SLURM_ARRAY_TASK_ID/$shards --out $(printf %q "$out")/shard-\$SLURM_ARRAY_TASK_ID")

# The merge, once every task has ended (afterany: a shard with an unreadable tile ends
# with exit 1 but finished, and the merged report says so; a shard that did not finish
# makes merge exit 2 naming it). Merge hard-links the files, so it needs little time.
dirs=()
for ((k = 0; k < shards; k++)); do dirs+=("$out/shard-$k"); done
merge=$(sbatch --parsable "${site[@]}" --job-name=district-merge --dependency="afterany:$array" \
  --cpus-per-task=1 --mem=2G --time=01:00:00 --output="$out/logs/merge.log" \
  --wrap="$(quote "$bin" merge "${dirs[@]}" --out "$out/merged")")

echo "submitted: shards $array (array 0-$((shards - 1))), merge $merge (after them)"
echo "logs in $out/logs/; the merged run in $out/merged/"
