# Session 8, seed 1: train-s7-base-teacher1.yaml (data/s7-train, hazard target) with
# infra_dropout 0.5 instead of 0.15: the RSU view blanked and flagged in half the training frames,
# so that the teacher cannot lean on it as a fingerprint of the training world. Compare with
# train-s7-vehicle-only-teacher{1,2,3}.yaml (same data, same objective, no view).
seed: 1
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s8-drop50-t1
data:
  train: [data/s7-train]
stages:
  - name: teacher
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.5       # blank + flag the RSU view in half the frames (session 8)
    semantic_weight: 10      # dense pre-training of the encoder on seal/semantic maps (both views)
    hazard_weight: 10        # BCE of the head; L_gen is ~25-80 per sample, so 1 barely registers
