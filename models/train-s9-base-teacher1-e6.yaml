# Session 9: train-s9-base-teacher1.yaml with 6 epochs instead of 3 (the 3-epoch teachers were
# not converged: two vehicle-only seeds differed by 15.6 % on data/s9-test).
seed: 1
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s9-base-t1-e6
data:
  train: [data/s9-train]
stages:
  - name: teacher
    preset: teacher
    epochs: 6
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.15
    semantic_weight: 10      # dense pre-training of the encoder on seal/semantic maps (both views)
    hazard_weight: 10        # BCE of the auxiliary hazard head (trainer.hpp)
