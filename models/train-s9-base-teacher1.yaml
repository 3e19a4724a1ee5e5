# Session 9, seed 1: train-s8-base-teacher1.yaml on data/s9-train instead of data/s8-train. The
# only change is the data: seal-gen --decisive-hazards keeps only the hazard twins in which the
# hazard decides the ego's future after the recorded frames (the ego moves identically in both
# twins over the frames and their history; the 4.5 s waypoints differ by > 1 m).
# Pairs with train-s9-vehicle-only-teacher{1,2}.yaml (seed 2 of this arm was not run: CPU time).
seed: 1
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s9-base-t1
data:
  train: [data/s9-train]
stages:
  - name: teacher
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.15
    semantic_weight: 10      # dense pre-training of the encoder on seal/semantic maps (both views)
    hazard_weight: 10        # BCE of the auxiliary hazard head (trainer.hpp)
