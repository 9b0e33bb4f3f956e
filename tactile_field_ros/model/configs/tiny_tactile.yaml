# Tiny model, full tactile loss (paper §III-B): the "ours" run. Paths are relative to this file.
# Train: tactile-field train tactile_field_ros/model/configs/tiny_tactile.yaml
model: tiny
dataset: ../../../data/dataset
out_dir: ../../../runs/tiny_tactile
init: null              # e.g. the photometric-only run's checkpoint, to fine-tune it as the paper does
mode: tactile
epochs: 20
batch_size: 4
lr: 5.0e-3
lr_min: 1.0e-4
betas: [0.9, 0.95]
freeze: []              # tiny trains from scratch; the paper's freezing is [encoder, camera_embedder, pos_embed, transformer]
loss: {w1: 0.8, w2: 0.2, lambda1: 0.5, lambda2: 1.0, lambda3: 0.25, lambda4: 0.5}
side_views: 2
patch_size: 32
voxel_samples: 4096
device: cpu
amp: false
seed: 0
name: tiny_tactile
