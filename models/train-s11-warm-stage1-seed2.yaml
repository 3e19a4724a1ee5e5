# Session 11 (seed 2 of the same recipe), warm start, shared first stage: the session-9 vehicle-only teacher recipe
# (train-s9-vehicle-only-teacher1-e6.yaml) for 4 epochs on data/s10-train. Both second stages
# (train-s11-warm-view-seed2.yaml with the infrastructure view, train-s11-warm-vonly-seed2.yaml without it)
# start from its epoch-4 checkpoint, so the two arms differ only in their last 2 epochs.
seed: 2
threads: 1                 # one LibTorch thread per job on the shared 2-core machine
device: auto
out_dir: runs/s11-warm-stage1-seed2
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
