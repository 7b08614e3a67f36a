# Records the simulated Bumblebee2 stereo pair (320×240) in the approach scene: left and right
# images as PNG folders and the truth as JSON lines, the formats its `file` backend reads. The
# stereo calibration is written where `calibration` points (a source's path is not moved by
# --out, so give it on the command line):
#   saccade run configs/examples/sim_record_bumblebee.yaml --out /tmp/rec \
#     --set stereo.calibration=/tmp/rec/recording/bumblebee/stereo.yml
# sim_replay_bumblebee.yaml plays the recording back (docs/drivers.md).
saccade: 1
name: sim_record_bumblebee
nodes:
  stereo:
    plugin: saccade.drivers.bumblebee
    params: { backend: sim, scene: ../scenes/approach.yaml, resolution: 320x240, end: 2 }
  left:
    plugin: saccade.io.image_writer
    inputs: { image: stereo.left }
    params: { path: "recording/bumblebee/left/left_{index:06}.png", png_compression: 1 }
  right:
    plugin: saccade.io.image_writer
    inputs: { image: stereo.right }
    params: { path: "recording/bumblebee/right/right_{index:06}.png", png_compression: 1 }
  truth:
    plugin: saccade.io.jsonl_writer
    inputs: { text: stereo.truth }
    params: { path: recording/bumblebee/truth.jsonl }
