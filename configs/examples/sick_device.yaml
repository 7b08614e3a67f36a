# The SICK 3D scanner with `backend: device`: an LMS 2xx over its binary telegram protocol on a
# nodding mount whose tilt axis speaks the pan-tilt unit's ASCII protocol. Without the hardware,
# the SICK emulator stands in for both — the scanner on loopback port 2112, its tilt axis on
# 2113, the slices rendered from the office and corridor scene at the tilt the axis has:
#   saccade emulate sick --listen tcp://127.0.0.1:2112 --tilt-listen tcp://127.0.0.1:2113 \
#       --scene configs/scenes/office_corridor.yaml --points 361 --slices 210 --ignore-stdin &
#   saccade run configs/examples/sick_device.yaml --frames 3 --out out/sick_device
# writes out/sick_device/recording/sick3d/scan_*.pcd (organized 361 × 210 clouds, as the sim
# backend's record config writes them) and prints the driver's counters after the profile
# (sick3d.scans, sick3d.bad_crc, …). At the LMS 2xx's 75 slices per second a scan takes about
# 3.5 s with the tilt steps; the emulator's --slice-rate 300 makes it faster. Faults to try on
# the emulator: --garbage 0.05 --truncate 0.02 --corrupt-crc 0.02 --error-reply 0.02
# --late 0.002 --late-ms 700 --disconnect-after 2000 --down-ms 1000.
# A real scanner: --set laser.address=/dev/ttyUSB0 (opened at 9600 Bd, then switched to
# laser.baud) and --set laser.tilt_address=/dev/ttyUSB1 (docs/drivers.md: wiring, permissions,
# udev rules). An LMS1xx/5xx over CoLa-A instead: `--protocol cola` on the emulator and
# `--set laser.protocol=cola --set laser.scan_frequency=50` here (a real one:
# laser.address=tcp://SCANNER_IP:2111; an LMS1xx allows 0.5° at 25 or 50 Hz, 0.25° at 25 Hz).
# The same graph with `--set laser.backend=sim --set
# laser.scene=configs/scenes/office_corridor.yaml` renders the scans instead.
saccade: 1
name: sick_device
mode: live
nodes:
  laser:
    plugin: saccade.drivers.sick3d
    params:
      backend: device
      address: tcp://127.0.0.1:2112
      tilt_address: tcp://127.0.0.1:2113
      points: "361"
      slices: "210"
      baud: 38400
      tilt_speed: 120
      latency: 0.0
      reconnect_max: 5
  scans:
    plugin: saccade.io.pcd_writer
    inputs: { points: laser.points }
    params: { path: "recording/sick3d/scan_{index:06}.pcd", encoding: binary }
