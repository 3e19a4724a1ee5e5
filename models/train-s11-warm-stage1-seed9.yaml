# Session 17 (replication, models/session17-replication.mk): seed 9 of the session-11 shared first stage (train-s11-warm-stage1.yaml: the
# session-9 vehicle-only teacher recipe for 4 epochs on data/s10-train), the start of
# train-s11-warm-vonly-plain-seed9.yaml and train-s16-bigcells-seed9.yaml.
seed: 9
threads: 1                 # one LibTorch thread per job on the shared 2-core machine
device: auto
out_dir: runs/s11-warm-stage1-seed9
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 4
    batch_size: 32
    lr: 5.0e-4
    semantic_weight: 10      # dense pre-training of the encoder on seal/semantic maps (vehicle view)
    hazard_weight: 10        # BCE of the auxiliary hazard head (trainer.hpp)
    ablations: {infrastructure: false}
