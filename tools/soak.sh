#!/usr/bin/env bash
# Soak test: runs a closed-loop scenario over DDS for MINUTES, samples resident memory, open file
# descriptors and threads of seal-launch and every agent it started (pids.json) every INTERVAL
# seconds, then stops the run with SIGINT (as Ctrl-C does) and checks that no finished episode was
# lost (results.json's episodes_done against episodes.csv). Writes into OUT:
#   soak.csv   t_s,process,pid,rss_kib,fds,threads  (one row per process per sample)
#   soak.json  per process: samples, RSS first/last/max, RSS slope after the warm-up [KiB/min]
#              (least squares), FDs and threads first/max; the run's episodes and exit status
#   soak.png   RSS over time per process (gnuplot)
#   run/       the seal-launch run folder
# Usage: tools/soak.sh [-m MINUTES] [-i INTERVAL_S] [-w WARMUP_MIN] [-o OUT] [-b BIN_DIR]
#                      [-- SEAL-LAUNCH ARGS...]
# Defaults: 30 min, 10 s, 2 min warm-up, OUT soak-<date>, BIN build/bin, and
#   scenarios/closed-loop.yaml --set closed_loop.episodes=100000 --set timeout_s=86400
# Exits 1 when the run lost results or did not start, 2 on bad arguments.
set -euo pipefail
cd "$(dirname "$0")/.."

minutes=30 interval=10 warmup=2 out="" bin=build/bin
usage() { sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; }
while getopts "m:i:w:o:b:h" opt; do
  case $opt in
    m) minutes=$OPTARG ;;
    i) interval=$OPTARG ;;
    w) warmup=$OPTARG ;;
    o) out=$OPTARG ;;
    b) bin=$OPTARG ;;
    h) usage; exit 0 ;;
    *) usage >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
# -m and -i are positive numbers, -w a number >= 0.
# number VALUE [zero_ok]
number() { [[ $1 =~ ^[0-9]+([.][0-9]+)?$ ]] && awk -v x="$1" -v z="${2:-}" 'BEGIN{exit !(x > 0 || z)}'; }
number "$minutes" || { echo "soak: -m $minutes: expected a positive number" >&2; exit 2; }
number "$interval" || { echo "soak: -i $interval: expected a positive number" >&2; exit 2; }
number "$warmup" 1 || { echo "soak: -w $warmup: expected a number >= 0" >&2; exit 2; }
[ -x "$bin/seal-launch" ] || { echo "soak: $bin/seal-launch not found (build first: make)" >&2; exit 2; }
launch_args=("$@")
if [ ${#launch_args[@]} -eq 0 ]; then
  launch_args=(scenarios/closed-loop.yaml --set closed_loop.episodes=100000 --set timeout_s=86400)
fi
out=${out:-soak-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
csv="$out/soak.csv"
echo "t_s,process,pid,rss_kib,fds,threads" > "$csv"

"$bin/seal-launch" "${launch_args[@]}" --out "$out/run" > "$out/launch.log" 2>&1 &
launch=$!
stop_run() { kill -INT "$launch" 2> /dev/null || true; }
trap 'stop_run; wait "$launch" 2>/dev/null; exit 130' INT TERM

# One row per live process: VmRSS and Threads from /proc/PID/status, FDs from /proc/PID/fd.
sample() {
  local t=$1 name pid
  while read -r name pid; do
    [ -r "/proc/$pid/status" ] || continue
    local rss threads fds
    rss=$(awk '/^VmRSS:/{print $2}' "/proc/$pid/status" 2> /dev/null) || continue
    threads=$(awk '/^Threads:/{print $2}' "/proc/$pid/status" 2> /dev/null) || continue
    fds=$(find "/proc/$pid/fd" -mindepth 1 -maxdepth 1 2> /dev/null | wc -l)
    [ -n "$rss" ] && echo "$t,$name,$pid,$rss,$fds,$threads" >> "$csv"
  done < <(
    echo "launch $launch"
    [ -f "$out/run/pids.json" ] && tr -d '{}"' < "$out/run/pids.json" | tr ',' '\n' | tr ':' ' '
  )
}

echo "soak: $minutes min, a sample every ${interval}s; run folder $out/run, samples $csv"
start=$(date +%s.%N)
end=$(awk -v s="$start" -v m="$minutes" 'BEGIN{printf "%.3f", s + 60*m}')
next=$start
while kill -0 "$launch" 2> /dev/null; do
  now=$(date +%s.%N)
  [ "$(awk -v n="$now" -v e="$end" 'BEGIN{print (n>=e)}')" = 1 ] && break
  t=$(awk -v n="$now" -v s="$start" 'BEGIN{printf "%.1f", n-s}')
  sample "$t"
  # A terminal gets one updating line; a log one line a minute.
  if [ -t 1 ]; then
    printf '\rsoak: %6.0f s of %.0f' "$t" "$(awk -v m="$minutes" 'BEGIN{print 60*m}')"
  elif [ "$(awk -v t="$t" -v i="$interval" 'BEGIN{print (t % 60 < i)}')" = 1 ]; then
    echo "soak: $t s of $(awk -v m="$minutes" 'BEGIN{print 60*m}')"
  fi
  next=$(awk -v x="$next" -v i="$interval" 'BEGIN{printf "%.3f", x+i}')
  pause=$(awk -v x="$next" -v n="$(date +%s.%N)" 'BEGIN{d=x-n; printf "%.3f", (d>0?d:0)}')
  sleep "$pause"
done
[ -t 1 ] && echo
ended_early=0
kill -0 "$launch" 2> /dev/null || ended_early=1
stop_run
set +e
wait "$launch"
rc=$?
set -e
trap - INT TERM

tools/soak_summary.sh "$out" "$warmup" "$rc" "$ended_early"
