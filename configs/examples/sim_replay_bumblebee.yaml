# Plays back a recording of sim_record_bumblebee.yaml through the Bumblebee's `file` backend.
# Paths are relative to this file; for a recording made with --out DIR:
#   saccade run configs/examples/sim_replay_bumblebee.yaml --out /tmp/replay \
#     --set stereo.left=DIR/recording/bumblebee/left --set stereo.right=DIR/recording/bumblebee/right \
#     --set stereo.truth=DIR/recording/bumblebee/truth.jsonl \
#     --set stereo.calibration=DIR/recording/bumblebee/stereo.yml
# The truth objects of the left camera are written to replay/bumblebee_objects.jsonl.
saccade: 1
name: sim_replay_bumblebee
nodes:
  stereo:
    plugin: saccade.drivers.bumblebee
    params:
      backend: file
      resolution: 320x240
      left: recording/bumblebee/left
      right: recording/bumblebee/right
      truth: recording/bumblebee/truth.jsonl
  objects:
    plugin: saccade.io.jsonl_writer
    inputs: { objects: stereo.truth_objects }
    params: { path: replay/bumblebee_objects.jsonl }
