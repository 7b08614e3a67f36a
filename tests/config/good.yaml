# A correct graph of the descriptor-only config test nodes (tests/config/nodes.c): a camera, a
# blend whose image comes from a pan-tilt unit moved by a controller (a feedback loop closed by
# a delayed edge), sound aligned to the frames, and a recorder. `saccade check` accepts it.
saccade: 1
name: feedback_loop
mode: replay
threads: 2
plugin_path: []
nodes:
  camera:
    plugin: test.config.camera
    params: {fps: 30, backend: sim, scene: scenes/room.yaml}
  blend:
    plugin: test.config.blend
    params:
      alpha: 0.5
      model: models/blend.bin
      weights: [0.2, 0.3, 0.5]
    inputs:
      image: ptu.view
      bias: {from: sound.bias, sync: latest, max_age_ms: 100}
  sound:
    plugin: test.config.sound
    trigger: frame
    inputs:
      frame: camera.color
      audio: {from: camera.audio, sync: window, span_ms: 33}
  ctl:
    plugin: test.config.controller
    inputs: {map: blend.map}
  ptu:
    plugin: test.config.ptu
    inputs:
      command: {from: ctl.command, delay: 1, queue: 2}
  record:
    plugin: test.config.sink
    params: {file: out/record.txt}
    inputs:
      image: blend.map
      vector: {from: ctl.command, sync: exact}
