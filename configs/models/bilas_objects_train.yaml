# Training graph of the BILAS focus-region classifier (configs/frintrop_bilas.yaml, §6 of
# Frintrop et al. 2005): a patch -> Haar-like features (every feature of the 24 px window,
# position and size steps 2: 10,344) -> AdaBoost, one-vs-all over the class folders. The
# chain `saccade train` runs each patch through (docs/cli.md); the patches are made by
# tests/systems/frintrop_bilas_dataset.py, and the whole procedure is in docs/systems.md
# ("Classification of the focus regions"):
#   saccade train --config configs/models/bilas_objects_train.yaml --node classifier \
#     --images PATCHES/reflectance --group-delimiter _ --holdout 0.2 --seed 1 \
#     --model configs/models/bilas_objects.txt
# The haar params here must equal those of the `haar` node in frintrop_bilas.yaml (the model's
# feature numbers refer to this feature set).
saccade: 1
name: bilas_objects_train
nodes:
  patch:
    plugin: saccade.io.image_sequence_source
    params: { path: ., format: gray8 }
  haar:
    plugin: saccade.features.haar
    inputs: { image: patch.image }
    params: { window: 24, position_step: 2, size_step: 2 }
  classifier:
    plugin: saccade.classify.adaboost
    inputs: { features: haar.features }
    params: { rounds: 50 }
