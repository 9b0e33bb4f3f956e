# Tiny model, full tactile loss (paper §III-B): the "ours" run. Paths are relative to this file.
# Train: tactile-field train tactile_field_ros/model/configs/tiny_tactile.yaml (scripts/train_tiny.sh runs it).
model: tiny
dataset: ../../../data/dataset
out_dir: ../../../runs/tiny_tactile
init: null              # e.g. the photometric-only run's checkpoint, to fine-tune it as the paper does
mode: tactile
epochs: 100             # an upper bound: the wall-clock budget ends the run (lr_schedule: time)
max_minutes: 29.0       # the issue's <= 30 min budget
lr_schedule: time       # cosine over the 29 minutes, so it completes whatever the step rate
batch_size: 4
lr: 2.0e-3              # the paper's 5e-3 fine-tunes a pretrained LRM; from scratch: a lower peak + warm-up (untuned)
lr_min: 1.0e-5
warmup_steps: 100
betas: [0.9, 0.95]
freeze: []              # tiny trains from scratch; the paper's freezing is [encoder, camera_embedder, pos_embed, transformer]
loss: {w1: 0.8, w2: 0.2, lambda1: 0.5, lambda2: 1.0, lambda3: 0.25, lambda4: 0.5}
side_views: 2
patch_size: 16          # 16x16 patches of views resized to 16..64 px: 4x fewer rays than 32, more steps
render_res_min: 16
render_res_max: 64
bg_color: [1.0, 1.0, 1.0]   # the dataset's rendered views have a white (segmented) background
voxel_samples: 8192
device: cpu
amp: false
num_threads: 1          # the two tiny runs train side by side on the 2 cores
seed: 0
name: tiny_tactile
