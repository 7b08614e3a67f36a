# Training graph of the place classifier of configs/biron_places.yaml (the gist place
# recognition paper §3.1-3.2): an image -> gist features (all 1196) -> AdaBoost, 50 rounds,
# one-vs-all over the rooms. The chain `saccade train` runs each image through (docs/cli.md);
# the images are made by tests/systems/biron_places_dataset.py from the training tour
# configs/scenes/apartment_train.yaml (a folder per room), which also runs this command:
#   saccade train --config configs/models/biron_places_train.yaml --node places \
#     --images DATA/train --holdout 0 --model configs/models/biron_places.txt
# The gist params here (width, height) must equal those of the `gist` node in biron_places.yaml
# (the model's feature numbers refer to this feature set).
saccade: 1
name: biron_places_train
nodes:
  frame:
    plugin: saccade.io.image_sequence_source
    params: { path: ., format: bgr8 }
  gist:
    plugin: saccade.features.gist
    inputs: { image: frame.image }
    params: { width: 160, height: 120 }
  places:
    plugin: saccade.classify.adaboost
    inputs: { features: gist.features }
    params: { rounds: 50 }
