# Session 14, stage 2 of 3 (seed 3): as train-s12-cells-seed3.yaml (image encoder + RSU hazard-cell
# head alone, from the vehicle-only stage 1) with the cell head conditioned on the ego
# (hazard_context: an MLP over each raw RSU token, its cell position, the mean of the text
# encoder over the description and the ego-state embedding; config.hpp). The text encoder and
# ego_mlp train with the head here. Judged by its frame AUC on data/s12-val against the
# session-12 head (0.66-0.71) and the label-only ceiling with the ego's route (0.82).
seed: 3
threads: 1
device: auto
out_dir: runs/s14-ctxcells-seed3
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
    init_from: runs/s11-warm-stage1-seed3/teacher_noinfra_epoch004.pt
