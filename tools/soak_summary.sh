#!/usr/bin/env bash
# Summarises a soak folder written by tools/soak.sh: soak.json (per process RSS, FDs, threads and
# the RSS slope after the warm-up by least squares), soak.png (gnuplot), and the check that no
# finished episode was lost. Usage: tools/soak_summary.sh OUT WARMUP_MIN LAUNCH_RC ENDED_EARLY
# Exits 1 when results are missing or lost.
set -euo pipefail
out=$1 warmup=$2 rc=$3 ended_early=$4
csv="$out/soak.csv"
results="$out/run/results.json"

# Per process: samples, RSS first/last/max [KiB], slope over t >= warm-up [KiB/min], FDs, threads.
per_process=$(awk -F, -v w="$warmup" '
  NR == 1 { next }
  {
    p = $2; t = $1 / 60.0
    if (!(p in n)) { order[++k] = p; rss0[p] = $4; fd0[p] = $5; th0[p] = $6 }
    n[p]++; rss1[p] = $4
    if ($4 > rssmax[p]) rssmax[p] = $4
    if ($5 > fdmax[p]) fdmax[p] = $5
    if ($6 > thmax[p]) thmax[p] = $6
    if (t >= w) { m[p]++; st[p] += t; sr[p] += $4; stt[p] += t * t; str[p] += t * $4; t1[p] = t
                  if (!(p in tw)) tw[p] = t }
  }
  END {
    for (i = 1; i <= k; i++) {
      p = order[i]; d = m[p] * stt[p] - st[p] * st[p]
      slope = (m[p] >= 3 && d > 0) ? (m[p] * str[p] - st[p] * sr[p]) / d : "null"
      printf "%s\"%s\": {\"samples\": %d, \"rss_kib\": {\"first\": %d, \"last\": %d, \"max\": %d}, " \
             "\"rss_slope_kib_per_min\": %s, \"slope_window_min\": [%s, %s], " \
             "\"fds\": {\"first\": %d, \"max\": %d}, \"threads\": {\"first\": %d, \"max\": %d}}", \
             (i > 1 ? ", " : ""), p, n[p], rss0[p], rss1[p], rssmax[p], \
             (slope == "null" ? "null" : sprintf("%.1f", slope)), \
             (m[p] ? sprintf("%.2f", tw[p]) : "null"), (m[p] ? sprintf("%.2f", t1[p]) : "null"), \
             fd0[p], fdmax[p], th0[p], thmax[p]
    }
  }' "$csv")

lost=1 done_eps=null rows=0
if [ -f "$results" ]; then
  done_eps=$(grep -o '"episodes_done": *[0-9]*' "$results" | head -1 | grep -o '[0-9]*$' || echo null)
  episodes_csv=$(find "$out/run" -name episodes.csv | head -1)
  [ -n "$episodes_csv" ] && rows=$(($(wc -l < "$episodes_csv") - 1))
  [ "$done_eps" != null ] && [ "$rows" -ge "$done_eps" ] && [ "$done_eps" -gt 0 ] && lost=0
fi
cat > "$out/soak.json" << EOF
{"processes": {$per_process},
 "warmup_min": $warmup, "launch_exit": $rc, "ended_before_the_soak": $([ "$ended_early" = 1 ] && echo true || echo false),
 "episodes_done": $done_eps, "episodes_csv_rows": $rows, "results_lost": $([ $lost = 1 ] && echo true || echo false)}
EOF

if command -v gnuplot > /dev/null; then
  procs=$(awk -F, 'NR > 1 && !seen[$2]++ { print $2 }' "$csv")
  plot=""
  for p in $procs; do
    plot+="${plot:+, }'< grep \",$p,\" $csv' using (\$1/60):(\$4/1024) with lines title '$p'"
  done
  gnuplot -e "set terminal pngcairo size 900,500; set output '$out/soak.png'; set datafile separator ',';
    set xlabel 'minutes'; set ylabel 'resident memory [MiB]'; set key outside; set grid;
    plot $plot" 2> /dev/null || gnuplot -e "set terminal png size 900,500; set output '$out/soak.png';
    set datafile separator ','; set xlabel 'minutes'; set ylabel 'resident memory [MiB]'; set grid;
    plot $plot"
fi

echo "soak: summary in $out/soak.json, plot $out/soak.png"
awk -F, 'NR > 1 { last[$2] = $0 } END { for (p in last) print "  last sample " last[p] }' "$csv"
grep -o '"[a-z_]*": {"samples"[^}]*}[^}]*}[^}]*}[^}]*}' "$out/soak.json" | sed 's/^/  /' || true
if [ $lost = 1 ]; then
  echo "soak: results missing or lost: episodes_done $done_eps, episodes.csv rows $rows (launch exit $rc)" >&2
  exit 1
fi
echo "soak: episodes_done $done_eps, all in episodes.csv; launch exit $rc"
