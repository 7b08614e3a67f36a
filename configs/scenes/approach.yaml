# People approaching the robot, for system 2 (fuzzy interest from distance, angle and head
# pose): a Bumblebee stereo camera on a pan-tilt unit, 1.2 m above the floor, in a 14 x 10 m
# hall. Four people come from several distances (1.2 to 5 m) and angles (0, +25, -12, -25
# degrees from the robot's heading, all within the camera's view without panning), some
# looking at the robot, some away, with head turns over time. Walls, floor and pillars are
# textured so that stereo matching works. Schema: docs/scenes.md.
#
# The robot stands at (2, 5) facing +x, so a person at distance d and angle a (left positive)
# stands at (2 + d cos a, 5 + d sin a); the positions below are computed that way.
name: approach
seed: 2
duration: 30

rooms:
  - label: hall
    min: [0, 0]
    max: [14, 10]
    height: 3.5
    floor: {color: "#8c8a84", texture: {kind: noise, color2: "#5f5d58", scale: 0.03, contrast: 0.5}}
    ceiling: "#e8e8e4"
    walls: {color: "#c8c0b0", texture: {kind: noise, color2: "#8e8676", scale: 0.05, contrast: 0.5}}
    wall_materials:
      east: {color: "#b9a27f", texture: {kind: brick, color2: "#e0dcd2", scale: 0.25, contrast: 0.6}}

furniture:
  - {id: pillar1, label: pillar, shape: cylinder, center: [8.5, 2.5], size: [0.5, 0.5, 3.5],
     material: {color: "#bdb8ad", texture: {kind: stripes, color2: "#77736b", scale: 0.1}}}
  - {id: pillar2, label: pillar, shape: cylinder, center: [8.5, 7.5], size: [0.5, 0.5, 3.5],
     material: {color: "#bdb8ad", texture: {kind: stripes, color2: "#77736b", scale: 0.1}}}
  - {id: pillar3, label: pillar, shape: cylinder, center: [12, 2.5], size: [0.5, 0.5, 3.5],
     material: {color: "#bdb8ad", texture: {kind: stripes, color2: "#77736b", scale: 0.1}}}
  - {id: pillar4, label: pillar, shape: cylinder, center: [12, 7.5], size: [0.5, 0.5, 3.5],
     material: {color: "#bdb8ad", texture: {kind: stripes, color2: "#77736b", scale: 0.1}}}
  - {id: bench, label: bench, center: [11, 5], size: [2.0, 0.5, 0.45],
     material: {color: "#6b4a2e", texture: {kind: wood, color2: "#42301c", scale: 0.05}}}
  - {id: plant, label: plant, shape: cylinder, center: [1.0, 9.0], size: [0.6, 0.6, 1.3],
     material: {color: "#2f6b2a", texture: {kind: noise, color2: "#163d12", scale: 0.03, contrast: 0.7}}}
  - {id: poster, label: poster, center: [13.99, 5.0, 1.3], size: [0.02, 0.9, 0.6], image_face: -x,
     material: {texture: {kind: image, image: textures/poster_abstract.png}}}

people:
  # Straight ahead, from 5 m to 1.2 m, looking at the robot; turns away and leaves at 10 s.
  - id: anna
    height: 1.68
    hair: "#2a1a10"
    shirt: {color: "#d0413c", texture: {kind: checker, color2: "#f0e6d8", scale: 0.05, contrast: 0.5}}
    trousers: "#22252e"
    path:
      - {t: 0, at: [7.0, 5.0], yaw_deg: 180}
      - {t: 2.0, at: [7.0, 5.0]}
      - {t: 6.5, at: [3.2, 5.0], yaw_deg: 180}
      - {t: 10.0, at: [3.2, 5.0], yaw_deg: 180}
      - {t: 10.5, at: [3.2, 5.0], yaw_deg: -90}
      - {t: 11.0, at: [3.2, 5.0], yaw_deg: -70}
      - {t: 15.5, at: [4.9, 0.8]}                     # out of view
    head:
      - {t: 0, look_at: robot}
      - {t: 9.5, look_at: robot}
      - {t: 10.5, yaw_deg: 0}
    voice: {espeak: en+f2, pitch: 60}
    speech:
      - {start: 7.0, end: 9.0, text: "Hello, are you the new robot?"}
  # From 4 m at +25 degrees to 2 m, first looking away (left), then at the robot, then away to
  # the other side, then slightly turned (about 25 degrees off the robot).
  - id: ben
    height: 1.85
    shoulder_width: 0.5
    hair: "#c9a66b"
    shirt: {color: "#2e7d4f", texture: {kind: stripes, color2: "#10301e", scale: 0.03, contrast: 0.6}}
    trousers: "#4a3b2a"
    path:
      - {t: 0, at: [5.63, 6.69], yaw_deg: -155}
      - {t: 4.0, at: [5.63, 6.69]}
      - {t: 7.5, at: [3.81, 5.85], yaw_deg: -155}
    head:
      - {t: 0, yaw_deg: 60}
      - {t: 10.0, yaw_deg: 60}
      - {t: 12.0, look_at: robot}
      - {t: 18.0, look_at: robot}
      - {t: 19.5, yaw_deg: -50, pitch_deg: 5}
      - {t: 25.0, yaw_deg: -50, pitch_deg: 5}
      - {t: 26.0, look_at: robot, yaw_deg: 25}
  # From 5 m at -12 degrees to 1.5 m, looking near the robot (20 degrees off), then at it.
  - id: chen
    height: 1.72
    head_width: 0.15
    hair: "#0e0e10"
    shirt: "#f2c230"
    trousers: "#1f2f4f"
    path:
      - {t: 0, at: [6.89, 3.96], yaw_deg: 168}
      - {t: 10.0, at: [6.89, 3.96]}
      - {t: 14.5, at: [3.47, 4.69], yaw_deg: 168}
    head:
      - {t: 0, yaw_deg: -40, pitch_deg: 15}          # looking at the floor ahead
      - {t: 10.0, look_at: robot, yaw_deg: 20}
      - {t: 20.0, look_at: robot, yaw_deg: 20}
      - {t: 21.0, look_at: robot}
  # At 4 m and -25 degrees facing north (sideways), looking away; turns her head to the robot
  # at 16-18 s, walks to 2.5 m at 24-26 s and keeps looking at it.
  - id: dana
    height: 1.60
    shoulder_width: 0.40
    hair: "#8a3a1a"
    shirt: {color: "#6a4c93", texture: {kind: noise, color2: "#3a2a53", scale: 0.02, contrast: 0.4}}
    trousers: "#2b2b2b"
    path:
      - {t: 0, at: [5.63, 3.31], yaw_deg: 90}
      - {t: 24.0, at: [5.63, 3.31], yaw_deg: 90}
      - {t: 26.0, at: [4.27, 3.94], yaw_deg: 155}
    head:
      - {t: 0, yaw_deg: -20}
      - {t: 16.0, yaw_deg: -20}
      - {t: 18.0, look_at: robot}

room_noise_db: 38

robot:
  path:
    - {t: 0, at: [2, 5], yaw_deg: 0}
  mounts:
    pantilt: {position: [0.1, 0, 1.2]}
    bumblebee: {position: [0.1, 0, 1.2]}
