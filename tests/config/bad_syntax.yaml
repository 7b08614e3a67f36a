# Malformed YAML: the flow list on line 5 is never closed.
saccade: 1
nodes:
  camera:
    params: {fps: [1, 2}
