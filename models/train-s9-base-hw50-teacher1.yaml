# Session 9, seed 1: train-s9-base-teacher1.yaml with the auxiliary hazard target weighted 50
# instead of 10, to force the fused tokens to carry what the RSU image shows of the hazard.
seed: 1
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s9-base-hw50-t1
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
    hazard_weight: 50        # BCE of the auxiliary hazard head (trainer.hpp); 10 in train-s9-base-teacher1.yaml
