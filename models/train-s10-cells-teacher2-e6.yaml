# Session 10: train-s9-base-teacher1-e6.yaml (seed 2) on data/s10-train (data/s9-train regenerated with
# the sidecar's future_yield_hidden_ids) plus the object-level RSU target hazard_cell_weight (trainer.hpp).
seed: 2
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s10-cells-t2-e6
data:
  train: [data/s10-train]
stages:
  - name: teacher
    preset: teacher
    epochs: 6
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.15
    semantic_weight: 10      # dense pre-training of the encoder on seal/semantic maps (both views)
    hazard_weight: 10        # BCE of the auxiliary hazard head (trainer.hpp)
    hazard_cell_weight: 50   # per RSU token: is the hidden road user the ego will yield to in this cell
