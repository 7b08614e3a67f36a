# Planted mistakes: each "expect LINE:COL MESSAGE" comment is one problem the loader must
# report at exactly that position (MESSAGE is part of its text), and it must report nothing
# else. Read by core/src/config_test.cpp and tests/config/check_test.py.
saccade: 1
name: planted_mistakes
mode: replya  # expect 6:7 mode 'replya' is not one of: replay, live (did you mean 'replay'?)
threads: 0  # expect 7:10 threads '0' must be an integer from 1 to 1024
plugins_path: []  # expect 8:1 unknown key 'plugins_path' (did you mean 'plugin_path'?)
nodes:
  camera:
    plugin: test.config.camera
    params: {fps: 500, backend: simm}
    # expect 12:19 param 'fps' = 500 is out of range [1, 120]
    # expect 12:33 'simm' is not one of: sim, file (did you mean 'sim'?)
  blend:
    # expect 15:3 node 'blend' (test.config.blend): missing required param 'model' (path)
    plugin: test.config.blend
    params:
      alpah: 0.5  # expect 19:7 unknown param 'alpah' (did you mean 'alpha'?)
      count: many  # expect 20:14 param 'count': 'many' is not an integer
      weights: [0.5]  # expect 21:16 param 'weights' has 1 element; allowed are 2 to 4
    inputs:
      image: ptu.view  # expect 23:7 cycle without a delay: blend -> ctl -> ptu -> blend
      bias: {from: sound.bias, sync: window}
      # expect 24:38 sync: window needs span_ms
  sound:
    plugin: test.config.sound
    inputs:
      audio: camera.depth
      # expect 29:14 type mismatch: camera.depth gives saccade.image but sound.audio takes saccade.audio
  ctl:
    plugin: test.config.controller
    inputs: {map: blend.map}
  ptu:
    plugin: test.config.ptu
    inputs: {command: ctl.command}
  gaze:
    # expect 37:3 node 'gaze' (test.config.controller): required input 'map' (saccade.image) is not connected
    plugin: test.config.controller
    input: {map: camera.color}  # expect 40:5 unknown key 'input' (did you mean 'inputs'?)
  heat:
    plugin: test.config.controller
    inputs: {map: camera.color}
    # expect 43:19 format mismatch: camera.color gives RGB8 but heat.map accepts GRAY32F
  record:
    plugin: test.config.sink
    params: {file: out/record.txt}
    inputs: {image: camra.color, vector: ctl.comand}
    # expect 48:21 unknown node 'camra' in 'camra.color' (did you mean 'camera'?)
    # expect 48:42 node 'ctl' (test.config.controller) has no output port 'comand' (did you mean 'command'?)
  detector:
    plugin: test.config.blnd  # expect 52:13 unknown plugin 'test.config.blnd' (did you mean 'test.config.blend'?)
    params: {whatever: 1}
    inputs: {image: camera.color}
  camera:  # expect 55:3 duplicate key 'camera' in nodes (first given at line 10)
    plugin: test.config.camera
  mixer:
    plugin: test.config.sound
    trigger: frames  # expect 59:14 node 'mixer' (test.config.sound) has no input port 'frames' (did you mean 'frame'?)
    inputs:
      audio: {from: camera.audio, sync: latest, span_ms: 20, delay: 2}
      # expect 61:49 span_ms applies only to sync: window (this input has sync: latest)
      # expect 61:69 delay '2' must be 0 or 1
