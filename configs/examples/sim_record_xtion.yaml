# Records the simulated Xtion in the living room to the files its `file` backend reads: color
# PNGs, 16-bit depth PNGs (mm), the two microphones as a float WAV and the truth as JSON lines.
#   saccade run configs/examples/sim_record_xtion.yaml --out /tmp/rec
# writes /tmp/rec/recording/xtion/{color,depth}/*.png, audio.wav and truth.jsonl (without --out,
# next to this file); sim_replay_xtion.yaml plays them back (docs/drivers.md).
saccade: 1
name: sim_record_xtion
nodes:
  xtion:
    plugin: saccade.drivers.xtion
    params: { backend: sim, scene: ../scenes/living_room.yaml, end: 2 }
  color:
    plugin: saccade.io.image_writer
    inputs: { image: xtion.color }
    params: { path: "recording/xtion/color/color_{index:06}.png", png_compression: 1 }
  depth:
    plugin: saccade.io.image_writer
    inputs: { image: xtion.depth }
    params: { path: "recording/xtion/depth/depth_{index:06}.png", png_compression: 1 }
  audio:
    plugin: saccade.io.wav_writer
    inputs: { audio: xtion.audio }
    params: { path: recording/xtion/audio.wav, format: float }
  truth:
    plugin: saccade.io.jsonl_writer
    inputs: { text: xtion.truth }
    params: { path: recording/xtion/truth.jsonl }
