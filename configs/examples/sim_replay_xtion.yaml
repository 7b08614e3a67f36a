# Plays back a recording of sim_record_xtion.yaml through the Xtion's `file` backend: the same
# color, depth, audio and truth packets, with the recorded timestamps. Paths are relative to this
# file (where the recording lands without --out); for a recording made with --out DIR:
#   saccade run configs/examples/sim_replay_xtion.yaml --out /tmp/replay \
#     --set xtion.color=DIR/recording/xtion/color --set xtion.depth=DIR/recording/xtion/depth \
#     --set xtion.audio=DIR/recording/xtion/audio.wav --set xtion.truth=DIR/recording/xtion/truth.jsonl
# The truth objects are written to replay/xtion_objects.jsonl.
saccade: 1
name: sim_replay_xtion
nodes:
  xtion:
    plugin: saccade.drivers.xtion
    params:
      backend: file
      color: recording/xtion/color
      depth: recording/xtion/depth
      audio: recording/xtion/audio.wav
      truth: recording/xtion/truth.jsonl
  objects:
    plugin: saccade.io.jsonl_writer
    inputs: { objects: xtion.truth_objects }
    params: { path: replay/xtion_objects.jsonl }
