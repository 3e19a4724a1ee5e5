#!/bin/sh
# Collision rate of the objects-safety arm against the RSU object lists' delay and loss, on the
# first N worlds of an evaluation file of this folder, through seal-closedloop's emulated link
# (objects_delay_ms, objects_loss; docs/closed-loop.md, "Safety layer"). The delay points use a
# 3 s staleness so that old lists are still used (moved on at their speed); the loss points the
# vehicle's default 500 ms. A point whose results.json is complete is not run again. Each point
# also gets its paired difference to the unimpaired point over the same worlds (vs_*).
# The reference line is the file's vehicle-only-safety arm on the same worlds, from its full run
# (made first when missing). Writes results/NAME-link/points.csv and
# docs/figures/cooperative-safety-NAME-link.png (NAME: the file's stem).
#
# usage: experiments/cooperative-safety/link-sweep.sh CONFIG [EPISODES]   (default 100; run from
#        the repository root after make build; about 4 min per point on one core)
set -eu
[ $# -ge 1 ] || { echo "usage: $0 CONFIG.yaml [EPISODES]" >&2; exit 2; }
config=$1
episodes=${2:-100}
[ -f "$config" ] || { echo "link-sweep.sh: no such evaluation file: $config" >&2; exit 2; }
name=$(basename "$config" .yaml)
full=runs/cooperative-safety/$name
runs=runs/cooperative-safety/$name-link
out=experiments/cooperative-safety/results/$name-link
figure=docs/figures/cooperative-safety-$name-link.png
[ -x build/bin/seal-closedloop ] || { echo "link-sweep.sh: build/bin/seal-closedloop missing (make build)" >&2; exit 2; }
mkdir -p "$out"

complete() {  # the folder holds a complete run of $episodes episodes
  python3 -c "import json,sys; j=json.load(open(sys.argv[1]))['closed_loop']; \
sys.exit(0 if j['complete'] and j['episodes_done']==int(sys.argv[2]) else 1)" \
    "$1/results.json" "$episodes" 2>/dev/null
}

point() {  # folder name, then --set arguments
  run=$1; shift
  if complete "$runs/$run"; then echo "$run: done before"; return; fi
  echo "$run: running $episodes episodes" >&2
  build/bin/seal-closedloop "$config" --episodes "$episodes" --quiet \
    --set 'arms=[objects-safety]' "$@" --out "$runs/$run" >/dev/null
}

for d in 0 500 1000 2000; do
  point "delay-$d" --set objects_delay_ms=$d --set objects_staleness_ms=3000
done
for l in 0.5 0.9; do point "loss-$l" --set objects_loss=$l; done

[ -f "$full/episodes.csv" ] || build/bin/seal-closedloop "$config" --quiet --out "$full" >/dev/null
python3 - "$runs" "$out/points.csv" "$full" <<'EOF'
import csv, json, random, sys
runs, out_csv, full = sys.argv[1], sys.argv[2], sys.argv[3]


def hits(path, arm):
    return {int(r["episode"]): int(r["collided"]) for r in csv.DictReader(open(path)) if r["arm"] == arm}


def paired(a, b):  # b - a over the same worlds: mean and 95 % percentile bootstrap (2000, seed 1)
    rng = random.Random(1)
    d = [b[k] - a[k] for k in sorted(a)]
    means = sorted(sum(rng.choice(d) for _ in d) / len(d) for _ in range(2000))
    return sum(d) / len(d), means[49], means[1949]


rows = ["kind,value,episodes,collision_rate,lo,hi,hazard_collisions,rsu_interventions,lists_lost,"
        "ticks_without_list,vs_no_impairment,vs_lo,vs_hi"]
first = hits(f"{runs}/delay-0/episodes.csv", "objects-safety")
for kind, folder, values in (("delay_ms", "delay", ("0", "500", "1000", "2000")), ("loss", "loss", ("0.5", "0.9"))):
    for v in values:
        j = json.load(open(f"{runs}/{folder}-{v}/results.json"))["closed_loop"]
        a = next(x for x in j["arms"] if x["arm"] == "objects-safety")
        c, s = a["collision_rate"], a["safety"]
        d = paired(first, hits(f"{runs}/{folder}-{v}/episodes.csv", "objects-safety"))
        rows.append(f"{kind},{v},{a['episodes']},{c['mean']},{c['lo']},{c['hi']},{a['hazard_collisions']},"
                    f"{s['rsu_interventions']},{s['rsu_lists_lost']},{s['rsu_ticks_without_list']},"
                    f"{d[0]:.3f},{d[1]:.3f},{d[2]:.3f}")
# The reference: vehicle-only-safety on the same worlds, from the full run of the file.
ref = {k: v for k, v in hits(f"{full}/episodes.csv", "vehicle-only-safety").items() if k in first}
d = paired(first, ref)
rows.append(f"reference,vehicle-only-safety,{len(ref)},{sum(ref.values()) / len(ref)},,,,,,,"
            f"{d[0]:.3f},{d[1]:.3f},{d[2]:.3f}")
open(out_csv, "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
EOF

ref=$(grep ^reference "$out/points.csv" | cut -d, -f4)
gnuplot <<EOF
set terminal pngcairo size 800,420 font ",10"
set output "$figure"
set datafile separator ","
set multiplot layout 1,2 title "objects-safety, $name ($episodes worlds, 95 % intervals)"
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
echo "wrote $out/points.csv and $figure"
