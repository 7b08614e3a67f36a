# The pan-tilt camera with `backend: device`: a FLIR / Directed Perception PTU over its ASCII
# protocol and a camera through OpenCV VideoCapture. Without the hardware, the PTU emulator
# stands in for both — a PTU-46 on loopback port 4000 and the simulated apartment seen from its
# camera, streamed as MJPEG over HTTP on port 4001:
#   saccade emulate ptu --listen tcp://127.0.0.1:4000 --camera-listen tcp://127.0.0.1:4001 \
#       --scene configs/scenes/apartment.yaml --width 640 --height 480 --fps 30 --ignore-stdin &
#   saccade run configs/examples/pantilt_device.yaml --frames 150 --out out/pantilt_device
# writes out/pantilt_device/pantilt_device.avi (the camera) and state.jsonl (pan, tilt, speeds,
# moving per frame) and prints the driver's counters after the profile. The unit turns to
# initial_pan/initial_tilt at start (--set ptu.initial_pan=-40). Faults to try on the emulator:
# --garbage 0.05 --truncate 0.02 --late 0.02 --late-ms 800 --error-reply 0.05
# --disconnect-after 500 --down-ms 2000 --camera-drop-after 100.
# A real unit: --set ptu.address=/dev/ttyUSB0 (9600 baud; ?baud= or ptu.baud for others) and
# --set ptu.camera=/dev/video0 (docs/drivers.md: permissions, udev rules).
# A Sony VISCA camera (EVI-D70, EVI-D31) instead: `--protocol visca` on the emulator and
# `--set ptu.protocol=visca` here (a real one: --set ptu.visca_model=evi-d31 for a D31,
# ptu.visca_address for a camera further down the chain).
saccade: 1
name: pantilt_device
mode: live
nodes:
  ptu:
    plugin: saccade.drivers.pantilt
    params:
      backend: device
      address: tcp://127.0.0.1:4000
      camera: http://127.0.0.1:4001/stream.mjpg
      width: 640
      height: 480
      fps: 30
      latency: 0.03
      pan_speed: 60
      tilt_speed: 60
      initial_pan: 30
      initial_tilt: -5
  video:
    plugin: saccade.io.video_writer
    inputs: { image: ptu.image }
    params: { path: pantilt_device.avi, fps: 30 }
  state:
    plugin: saccade.io.jsonl_writer
    inputs: { vector: ptu.state }
    params: { path: state.jsonl }
