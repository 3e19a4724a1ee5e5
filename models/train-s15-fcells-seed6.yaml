# Session 16: seed 6 of train-s15-fcells.yaml (the frozen-context cell stage: image encoder and the
# ego-conditioned hazard head learn, the text encoder and ego_mlp keep stage 1's weights).
# Then train-s15-fcoracle-seed6.yaml and train-s15-fcvonly-seed6.yaml.
seed: 6
threads: 1
device: auto
out_dir: runs/s15-fcells-seed6
data:
  train: [data/s10-train]
  val: [data/s12-val]
stages:
  - name: cells
    preset: teacher
    epochs: 6
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.0
    encoder_only: true
    semantic_weight: 1       # both views' semantic maps, so the vehicle view's features stay
    hazard_cell_weight: 5    # per RSU token: is the hidden road user the ego will yield to here
    hazard_token: true       # the cell head is the model's own (config.hpp)
    hazard_context: true     # ... and reads the ego context: description + ego state (session 14)
    freeze_hazard_context: true  # ... of stage 1, whose text encoder and ego_mlp stay as they are (session 15)
    init_from: runs/s11-warm-stage1-seed6/teacher_noinfra_epoch004.pt
