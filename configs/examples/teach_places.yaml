# Interactive training of the place classifier (the gist place recognition paper §4, "this is
# the kitchen"): the simulated pan-tilt camera makes the home tour of scenes/apartment.yaml,
# saccade.features.gist describes every frame, and saccade.classify.adaboost collects the
# frames under the room named by the timed utterances of teach_places.txt (read by
# saccade.io.text_source, clocked by the camera so that each line reaches the frame of its
# time) and retrains on "retrain", saving the model to `save_to`. Frames before the first
# retrain give no label; after it every frame is classified.
#   saccade run configs/examples/teach_places.yaml --out out/teach_places
#   python3 configs/examples/teach_places.py out/teach_places     # accuracy against truth
# writes labels.jsonl (the label of every classified frame) and truth.jsonl (the simulator's
# truth, with `room`) to out/teach_places, and the model to out/teach_places/places_model.txt
# of the repository (save_to is not a sink's path: it is taken relative to this file).
saccade: 1
name: teach_places
mode: replay
threads: 2
nodes:
  camera:
    plugin: saccade.drivers.pantilt
    params: { backend: sim, scene: ../scenes/apartment.yaml, fps: 5, width: 320, height: 240 }
  gist:
    plugin: saccade.features.gist
    inputs: { image: camera.image }
  speech:
    plugin: saccade.io.text_source
    inputs: { clock: camera.image }
    params: { path: teach_places.txt }
  places:
    plugin: saccade.classify.adaboost
    inputs:
      features: gist.features
      teach: speech.text          # sync latest: the node applies each packet once
    params: { rounds: 50, save_to: ../../out/teach_places/places_model.txt }
  labels_log:
    plugin: saccade.io.jsonl_writer
    inputs: { text: places.label }
    params: { path: labels.jsonl }
  truth_log:
    plugin: saccade.io.jsonl_writer
    inputs: { text: camera.truth }
    params: { path: truth.jsonl }
