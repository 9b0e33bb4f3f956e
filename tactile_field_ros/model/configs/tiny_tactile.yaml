# Tiny model, full tactile loss (paper §III-B): the "ours" run. Paths are relative to this file.
# As the paper does with OpenLRM, ours fine-tunes a photometrically pretrained network with the full loss and the
# paper's freezing: `init` is the photometric-only run's first-epoch checkpoint (930 steps, ~11 min of 1 core),
# which scripts/train_tiny.sh copies to runs/tiny_photometric_only/pretrain once that run has written it.
# Trained from scratch with the full loss (24 min), the tiny model collapsed to a position-independent field
# (soft IoU stuck at 0.965, the constant that minimizes the weighted MSE), and so did a fine-tune at beta 500:
# the class-balanced wMSE is lowest for a constant ~0.4 when contacts cannot be localized yet, and at beta 500
# the soft IoU's sigmoids saturate (|S - tau| > 0.01) and give it no gradient. beta = 50 (the paper gives
# none; losses.DEFAULT_BETA is 500) keeps the soft IoU informative over +-0.1 of each tau. See weights/EVALUATION.md.
# Train: tactile-field train tactile_field_ros/model/configs/tiny_tactile.yaml (scripts/train_tiny.sh runs it).
model: tiny
dataset: ../../../data/dataset
out_dir: ../../../runs/tiny_tactile
init: ../../../runs/tiny_photometric_only/pretrain
mode: tactile
epochs: 100             # an upper bound: the wall-clock budget ends the run (lr_schedule: time)
max_minutes: 12.5       # + the ~10.5 min of shared pretraining: within the issue's <= 30 min
lr_schedule: time       # cosine over the 12.5 minutes, so it completes whatever the step rate
batch_size: 4
lr: 1.0e-3              # the paper's 5e-3 is for its large model; the tiny decoder's raw x100 output is sensitive
lr_min: 1.0e-5
warmup_steps: 50
betas: [0.9, 0.95]
freeze: [encoder, camera_embedder, pos_embed, transformer]   # the paper's: upsampler + decoder train
loss: {w1: 0.8, w2: 0.2, lambda1: 0.5, lambda2: 1.0, lambda3: 0.25, lambda4: 0.5, beta: 50.0}  # beta: see above
side_views: 2
patch_size: 16          # 16x16 patches of views resized to 16..64 px: 4x fewer rays than 32, more steps
render_res_min: 16
render_res_max: 64
bg_color: [1.0, 1.0, 1.0]   # the dataset's rendered views have a white (segmented) background
voxel_samples: 8192
device: cpu
amp: false
num_threads: 1          # trained beside the photometric-only run on the 2 cores
seed: 0
name: tiny_tactile
