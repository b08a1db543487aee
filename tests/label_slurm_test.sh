#!/usr/bin/env bash
# fls3d label on a real Slurm cluster (issue 20): a private one-node cluster
# (scripts/slurm_local.sh), scripts/label_slurm.sh as a job array of 4 shards
# over a simulated sequence of 16 triplets at 128x32, the merge, and two
# faults. The merged manifest and every label file must equal a local
# single-process `fls3d label` run:
#   *.npy, *.png          byte-identical
#   *.report.json, *.diagnosis.json  identical but for their wall-clock
#                         timings (wall_time_s, timings_s)
#   manifest.csv          byte-identical once the merged paths' shard_K/
#                         prefix is dropped (the files stay in the shards)
# Faults:
#   cancel  task 1 is frozen after its first frame and scancel'ed; the whole
#           array is resubmitted. Every frame recorded before is kept as it
#           was (same completion record inode), the tasks' logs label the
#           rest exactly once, and the merge is complete and identical.
#   node    the node dies (slurmd, step daemons, job processes SIGKILLed at
#           once) during shard 2 of a separate output, submitted alone
#           (FLS3D_SHARDS=4 --array=2): every final file left is complete
#           (equal to the reference); when the node is back, Slurm requeues
#           the task, which resumes and ends identical, no temporary left.
# When Slurm cannot start, this fails with slurm_local.sh's reason.
#   usage: label_slurm_test.sh FLS3D_BINARY WORK_DIR
set -euo pipefail

FLS3D=$(realpath "$1")
WORK=$2
SRC=$(cd "$(dirname "$0")/.." && pwd)
SLURM_LOCAL=$SRC/scripts/slurm_local.sh
STATE=$WORK/cluster
TIMEOUT_S=${FLS3D_SLURM_TEST_TIMEOUT_S:-120}  # for each wait below
export FLS3D

say() { printf '[label_slurm_test] %s\n' "$*"; }
fail() {
  say "FAIL: $*" >&2
  exit 1
}

# Leaves the cluster stopped whatever happens; shows the logs on failure.
finish() {
  local rc=$?
  if [ $rc -ne 0 ]; then
    for f in "$WORK"/logs/*.log "$STATE"/slurmctld.log "$STATE"/slurmd.log; do
      [ -f "$f" ] || continue
      say "--- last lines of $f" >&2
      tail -n 20 "$f" >&2
    done
  fi
  bash "$SLURM_LOCAL" stop "$STATE" || rc=1
  exit $rc
}

# wait_until WHAT COMMAND...: polls COMMAND every 10 ms, at most TIMEOUT_S.
wait_until() {
  local what=$1 limit=$((SECONDS + TIMEOUT_S))
  shift
  until "$@" >/dev/null; do
    [ $SECONDS -lt $limit ] || fail "timed out after ${TIMEOUT_S} s waiting for $what"
    sleep 0.01
  done
}

task_state() { squeue -h -t all -j "$1" -o %T 2>/dev/null | head -n 1; }
task_is() { [ "$(task_state "$1")" = "$2" ]; }
# True when no task of job array $1 is pending, running or completing.
array_ended() {
  ! squeue -h -t all -j "$1" -o %T 2>/dev/null |
    grep -qE 'PENDING|RUNNING|COMPLETING|CONFIGURING|REQUEUE|RESIZING|SUSPENDED'
}
show_states() {  # the array's tasks and their states, for the log
  squeue -h -t all -j "$1" -o '%i %T %r' | sort | sed 's/^/    /'
}

# The pid of the `fls3d label` process of OUT/shard_K (after exec).
label_pid() { pgrep -f -- "--output $1 --shard " | head -n 1; }

submit() {  # sbatch options...; prints the array's job id
  sbatch --parsable --cpus-per-task=1 --mem-per-cpu=256M \
    --output="$WORK/logs/%A_%a.log" "$@" "$SRC/scripts/label_slurm.sh" seq "$OUT"
}

# compare OUT [FRAME...]: the label files of OUT/shard_*/ (all frames, or
# those given) against local/: each in exactly one shard and equal to the
# reference; with all frames also the merged OUT/manifest.csv (shard_K/
# prefixes dropped, every path an existing file). With --partial, only the
# final files present are checked (a dead node's leftovers). One Python run:
# starting it per file is slow on a loaded machine.
compare() {
  python3 - "$@" <<'EOF'
import csv, glob, json, os, re, sys
args = sys.argv[1:]
partial = args[0] == "--partial"
if partial:
    args = args[1:]
out, frames = args[0], args[1:]
def fail(msg):
    print("[label_slurm_test] FAIL: " + msg, file=sys.stderr)
    sys.exit(1)
def strip(v):  # the wall-clock timings are not labels
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items()
                if k not in ("wall_time_s", "timings_s")}
    return [strip(x) for x in v] if isinstance(v, list) else v
def same(ref, got):
    if ref.endswith(".json"):
        return strip(json.load(open(ref))) == strip(json.load(open(got)))
    return open(ref, "rb").read() == open(got, "rb").read()
suffixes = (".elevation.npy", ".sigma.npy", ".mask.png", ".mask.npy",
            ".report.json", ".diagnosis.json")
all_frames = not frames
if all_frames:
    frames = [r["frame"] for r in csv.DictReader(open("local/manifest.csv"))]
found = {}
for path in glob.glob(os.path.join(out, "shard_*", "*")):
    found.setdefault(os.path.basename(path), []).append(path)
n = 0
for frame in frames:
    for suffix in suffixes:
        name = frame + suffix
        copies = found.get(name, [])
        if partial and not copies:
            continue
        if len(copies) != 1:
            fail("%s is in %d shard folders of %s, not 1" % (name, len(copies), out))
        if not same(os.path.join("local", name), copies[0]):
            fail("%s differs from local/%s%s" % (copies[0], name,
                 " (half-written)" if partial else ""))
        n += 1
if all_frames:
    merged = open(os.path.join(out, "manifest.csv")).read()
    if re.sub(r"(^|,)shard_[0-9]+/", r"\1", merged, flags=re.M) != \
            open("local/manifest.csv").read():
        fail(out + "/manifest.csv differs from local/manifest.csv")
    for row in csv.DictReader(open(os.path.join(out, "manifest.csv"))):
        for col in ("elevation", "sigma", "mask", "mask_npy", "report"):
            if not os.path.isfile(os.path.join(out, row[col])):
                fail("%s/manifest.csv names a missing %s" % (out, row[col]))
    print("[label_slurm_test] %s/manifest.csv equals the local one (%d rows)"
          % (out, merged.count("\n") - 1))
print("[label_slurm_test] %d label files of %s equal the local run's" % (n, out))
EOF
}

rm -rf "$WORK"
mkdir -p "$WORK/logs"
cd "$WORK"
trap finish EXIT

say "simulating 16 triplets at 128x32; labelling them locally (one process)"
"$FLS3D" simulate --recipe "$SRC/datasets/recipes/sample.json" --split test \
  --triplets 16 --output seq >/dev/null
[ "$(tail -n +2 seq/triplets.csv | wc -l)" -eq 16 ] || fail "seq has not 16 triplets"
"$FLS3D" label --dataset seq --output local --threads 1 2>/dev/null

bash "$SLURM_LOCAL" start "$STATE" || fail "the Slurm cluster did not start (reason above)"
export SLURM_CONF=$STATE/slurm.conf
sinfo | sed 's/^/    /'

# --- Fault 1: a task cancelled mid-run, then the array resubmitted. -------
OUT=out
first=$(submit --array=0-3)
say "array $first submitted (4 shards)"
wait_until "shard 1's fls3d label process" label_pid "$OUT/shard_1"
pid=$(label_pid "$OUT/shard_1")
wait_until "shard 1's first frame" test -e "$OUT/shard_1/000001.done"
kill -STOP "$pid"  # hold it mid-run, so that the cancel surely interrupts it
done_before=$(find "$OUT/shard_1" -name '*.done' | wc -l)
[ "$done_before" -lt 4 ] || fail "shard 1 finished before it could be cancelled"
scancel "${first}_1"
wait_until "array $first to end" array_ended "$first"
say "array $first after scancel ${first}_1 (shard 1 had $done_before of 4 frames):"
show_states "$first"
[ "$(task_state "${first}_1")" = CANCELLED ] || fail "${first}_1 is $(task_state "${first}_1"), not CANCELLED"
for t in 0 2 3; do
  [ "$(task_state "${first}_$t")" = COMPLETED ] || fail "${first}_$t is $(task_state "${first}_$t")"
done
find "$OUT" -name '*.done' -printf '%p %i\n' | sort >done_before.txt
recorded=$(wc -l <done_before.txt)

second=$(submit --array=0-3)
say "array $second resubmitted over the same output ($recorded of 16 frames recorded)"
wait_until "array $second to end" array_ended "$second"
show_states "$second"
labelled=0
for t in 0 1 2 3; do
  [ "$(task_state "${second}_$t")" = COMPLETED ] || fail "${second}_$t is $(task_state "${second}_$t")"
  line=$(grep '^labelled ' "logs/${second}_$t.log") || fail "no summary in logs/${second}_$t.log"
  say "  task $t: $line"
  labelled=$((labelled + $(echo "$line" | awk '{print $2}')))
done
[ $((labelled + recorded)) -eq 16 ] ||
  fail "the resubmitted array labelled $labelled frames; with the $recorded recorded that is not 16"
# A relabelled frame's record would be a new file (written by rename).
find "$OUT" -name '*.done' -printf '%p %i\n' | sort >done_after.txt
relabelled=$(comm -23 done_before.txt done_after.txt)
[ -z "$relabelled" ] || fail "frames finished before the cancel were labelled again: $relabelled"
[ "$(find "$OUT" -name '*.done' | wc -l)" -eq 16 ] || fail "not 16 completion records"

merge_log=$("$FLS3D" label --merge "$(echo $OUT/shard_{0..3} | tr ' ' ,)" --output "$OUT")
say "merge: $merge_log"
[[ "$merge_log" == "merged 16 frames (0 failed)"* ]] || fail "merge did not merge 16 frames"
compare "$OUT" || exit 1

# --- Fault 2: the node dies during a shard. --------------------------------
OUT=out_node
export FLS3D_SHARDS=4  # a partial array: shard 2 of 4 alone
third=$(submit --array=2)
wait_until "shard 2's fls3d label process" label_pid "$OUT/shard_2"
pid=$(label_pid "$OUT/shard_2")
wait_until "shard 2's first frame" test -e "$OUT/shard_2/000002.done"
kill -STOP "$pid"
bash "$SLURM_LOCAL" kill-node "$STATE"
left=$(find "$OUT/shard_2" -name '*.done' | wc -l)
say "node died during ${third}_2 with $left of 4 frames recorded; files left:"
ls -A "$OUT/shard_2" | tr '\n' ' ' | fold -w 76 | sed 's/^/    /'
echo
[ "$left" -lt 4 ] || fail "shard 2 finished before the node died"
compare --partial "$OUT" 000002 000006 000010 000014 || exit 1
say "every final file left is complete"
# What slurmctld does once the node has not answered for SlurmdTimeout: mark
# it down, which requeues its tasks (label_slurm.sh asks for --requeue).
scontrol update nodename=fls3d-node state=down reason="node died"
bash "$SLURM_LOCAL" start-node "$STATE"
# The requeued task waits for a begin time; start it now rather than in
# Slurm's two minutes.
wait_until "${third}_2 to be requeued" task_is "${third}_2" PENDING
say "after the node came back (the task requeued by Slurm):"
show_states "$third"
# Right after slurmd re-registers, slurmctld still sends the dead
# incarnation's node-failure kill, which can hit the relaunched task (seen
# once in CI as "CANCELLED ... DUE TO NODE FAILURE", state FAILED
# JobLaunchFailure). Let that settle before the relaunch.
sleep 5
scontrol update jobid="${third}_2" starttime=now
wait_until "array $third to end" array_ended "$third"
say "the requeued task ended:"
show_states "$third"
[ "$(task_state "${third}_2")" = COMPLETED ] || fail "${third}_2 is $(task_state "${third}_2")"
say "  task 2: $(grep '^labelled ' "logs/${third}_2.log" | tail -n 1)"
tmp=$(find "$OUT" -name '.*.tmp.*')
[ -z "$tmp" ] || fail "temporary files left: $tmp"
compare "$OUT" 000002 000006 000010 000014 || exit 1
say "shard 2 equals the local run's frames; PASS"
