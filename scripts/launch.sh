#!/usr/bin/env bash
# scripts/launch.sh N COMMAND [ARGS...] — starts N local processes of COMMAND as one
# torch.distributed job on this machine, the way torchrun --standalone --nproc-per-node N does:
# each gets RANK = LOCAL_RANK = 0..N-1, WORLD_SIZE = LOCAL_WORLD_SIZE = N, MASTER_ADDR (default
# 127.0.0.1) and MASTER_PORT (default: a free port), and lf's processes meet through c10d's TCP
# store there (docs/distributed.md). Rank 0's output passes through as is; other ranks' lines are
# prefixed with "[rank k]". When one process fails, the others are stopped and its exit code is
# returned; Ctrl-C reaches every process (they stop at their next safe point).
#   scripts/launch.sh 2 build/apps/lf/lf train --config configs/train/tiny.yaml --out out/train/ddp
set -uo pipefail
if [ $# -lt 2 ] || ! [[ "$1" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: scripts/launch.sh N COMMAND [ARGS...]   (N: number of processes, a whole number >= 1)" >&2
  exit 2
fi
N=$1; shift
export MASTER_ADDR="${MASTER_ADDR:-127.0.0.1}"
if [ -z "${MASTER_PORT:-}" ]; then  # a port nothing listens on (a connection to it is refused)
  for _ in $(seq 1 50); do
    p=$((20000 + RANDOM % 30000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then MASTER_PORT=$p; break; fi
  done
fi
export MASTER_PORT WORLD_SIZE="$N" LOCAL_WORLD_SIZE="$N"
pids=()
for ((r = 0; r < N; r++)); do
  if [ "$r" -eq 0 ]; then
    RANK=0 LOCAL_RANK=0 "$@" &
  else
    RANK=$r LOCAL_RANK=$r "$@" > >(sed -u "s/^/[rank $r] /") 2> >(sed -u "s/^/[rank $r] /" >&2) &
  fi
  pids+=($!)
done
stop_all() { for p in "${pids[@]}"; do kill -"$1" "$p" 2>/dev/null; done; }
trap 'stop_all INT' INT
trap 'stop_all TERM' TERM
rc=0
live=("${pids[@]}")
while [ ${#live[@]} -gt 0 ]; do
  done_pid=""
  wait -n -p done_pid "${live[@]}"
  status=$?
  [ -z "$done_pid" ] && continue  # a trapped signal interrupted the wait
  rest=()
  for p in "${live[@]}"; do [ "$p" != "$done_pid" ] && rest+=("$p"); done
  live=("${rest[@]+"${rest[@]}"}")
  if [ "$status" -ne 0 ] && [ "$rc" -eq 0 ]; then
    rc=$status
    echo "launch.sh: a process (pid $done_pid) exited with $status; stopping the others" >&2
    stop_all TERM
  fi
done
wait  # the output filters
exit "$rc"
