#!/bin/sh
# Collision rate of the objects-safety arm against the RSU object lists' delay and loss, on the
# first N worlds of non-yielding-hazards.yaml, through seal-closedloop's emulated link
# (objects_delay_ms, objects_loss; docs/closed-loop.md, "Safety layer"). The delay points use a
# 3 s staleness so that old lists are still used (moved on at their speed); the loss points the
# vehicle's default 500 ms. A point whose results.json is complete is not run again.
# Writes results/link/points.csv and docs/figures/cooperative-safety-link.png.
#
# usage: experiments/cooperative-safety/link-sweep.sh [EPISODES]   (default 100; run from the
#        repository root after make build; about 4 min per point on one core)
set -eu
episodes=${1:-100}
config=experiments/cooperative-safety/non-yielding-hazards.yaml
runs=runs/cooperative-safety
out=experiments/cooperative-safety/results/link
[ -x build/bin/seal-closedloop ] || { echo "link-sweep.sh: build/bin/seal-closedloop missing (make build)" >&2; exit 2; }
mkdir -p "$out"

complete() {  # the folder holds a complete run of $episodes episodes
  python3 -c "import json,sys; j=json.load(open(sys.argv[1]))['closed_loop']; \
sys.exit(0 if j['complete'] and j['episodes_done']==int(sys.argv[2]) else 1)" \
    "$1/results.json" "$episodes" 2>/dev/null
}

point() {  # name, then --set arguments
  name=$1; shift
  if complete "$runs/$name"; then echo "$name: done before"; return; fi
  echo "$name: running $episodes episodes" >&2
  build/bin/seal-closedloop "$config" --episodes "$episodes" --quiet \
    --set 'arms=[objects-safety]' "$@" --out "$runs/$name" >/dev/null
}

for d in 0 500 1000 2000; do
  point "delay-$d" --set objects_delay_ms=$d --set objects_staleness_ms=3000
done
for l in 0.5 0.9; do point "loss-$l" --set objects_loss=$l; done

[ -f "$runs/non-yielding-hazards/episodes.csv" ] || build/bin/seal-closedloop "$config" --quiet >/dev/null
python3 - "$runs" "$out/points.csv" <<'EOF'
import json, sys
runs, csv = sys.argv[1], sys.argv[2]
rows = ["kind,value,episodes,collision_rate,lo,hi,hazard_collisions,rsu_interventions,lists_lost,ticks_without_list"]
for kind, values in (("delay_ms", ("0", "500", "1000", "2000")), ("loss", ("0.5", "0.9"))):
    for v in values:
        j = json.load(open(f"{runs}/{'delay' if kind == 'delay_ms' else 'loss'}-{v}/results.json"))["closed_loop"]
        a = next(x for x in j["arms"] if x["arm"] == "objects-safety")
        c, s = a["collision_rate"], a["safety"]
        rows.append(f"{kind},{v},{a['episodes']},{c['mean']},{c['lo']},{c['hi']},{a['hazard_collisions']},"
                    f"{s['rsu_interventions']},{s['rsu_lists_lost']},{s['rsu_ticks_without_list']}")
# The reference: vehicle-only-safety on the same worlds, from the full run of the yaml.
n = int(rows[1].split(",")[2])
hits = [int(r.split(",")[5]) for r in open(f"{runs}/non-yielding-hazards/episodes.csv").read().splitlines()[1:]
        if r.split(",")[1] == "vehicle-only-safety" and int(r.split(",")[0]) < n]
rows.append(f"reference,vehicle-only-safety,{len(hits)},{sum(hits) / len(hits)},,,,,,")
open(csv, "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
EOF

ref=$(grep ^reference "$out/points.csv" | cut -d, -f4)
gnuplot <<EOF
set terminal pngcairo size 800,420 font ",10"
set output "docs/figures/cooperative-safety-link.png"
set datafile separator ","
set multiplot layout 1,2 title "objects-safety on non-yielding hidden hazards ($episodes worlds, 95 % intervals)"
set yrange [0:0.4]
set ylabel "collision rate"
set xlabel "RSU object list delay [ms] (staleness 3 s)"
set xrange [-200:2200]
plot "< grep ^delay_ms $out/points.csv" using 2:4:5:6 with yerrorlines lw 2 title "objects-safety", \
     $ref with lines dt 2 lc rgb "gray40" title "vehicle-only-safety"
set xlabel "RSU object list loss (staleness 0.5 s)"
set xrange [-0.1:1]
plot "< (grep ^delay_ms,0, $out/points.csv; grep ^loss $out/points.csv)" using 2:4:5:6 with yerrorlines lw 2 title "objects-safety", \
     $ref with lines dt 2 lc rgb "gray40" title "vehicle-only-safety"
unset multiplot
EOF
echo "wrote $out/points.csv and docs/figures/cooperative-safety-link.png"
