# Session 14 control (seed 3): vehicle only, 2 epochs from the same start as the with-view arms
# train-s14-ctxoracle-seed3.yaml / train-s14-ctxtoken-seed3.yaml (the ego-conditioned cell stage
# train-s14-ctxcells-seed3.yaml, whose image encoder, text encoder and ego MLP the cell target
# retrained), so that the two differ only in the RSU view (and its hazard token) in these 2
# epochs. Otherwise as train-s11-warm-vonly-plain-seed3.yaml.
seed: 3
threads: 1
device: auto
out_dir: runs/s14-ctxvonly-seed3
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s14-ctxcells-seed3/cells.pt
    ablations: {infrastructure: false}
