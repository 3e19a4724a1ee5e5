# Session 15 (seed 2): train-s14-ctxoracle-seed2.yaml with one change: in training the hazard
# token reads cross-fitted maps (hazard_maps: each training world's map from the head of
# train-s15-xfit-cells-f*-seed2.yaml that never saw it) instead of the exact targets, so the
# planner meets the misses and false alarms it will get from its own head at inference. The
# cell head keeps learning its targets; seal-eval runs it on its own head (one checkpoint).
seed: 2
threads: 1
device: auto
out_dir: runs/s15-xfit-seed2
data:
  train: [data/s10-train]
  val: [data/s12-val]
stages:
  - name: teacher
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    infra_dropout: 0.15
    hazard_cell_weight: 5
    hazard_token: true
    hazard_context: true
    hazard_maps: [out/s15/xfit-maps-seed2.csv]   # cross-fitted maps (each world marked by the head that never saw it)
    init_from: runs/s14-ctxcells-seed2/cells.pt
