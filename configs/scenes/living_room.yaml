# Living room for system 1 (audiovisual attention, the README demo): an Xtion with its two
# microphones on a standing robot, looking across a 6 x 5 m living room. One person walks
# across in front of the robot while talking, another sits on the sofa and talks later; the
# lights dim for a few seconds. Textured walls and floor (the north wall is plain white, with
# no texture), a sofa, a table, a shelf, a plant and a poster. Schema: docs/scenes.md.
name: living_room
seed: 1
duration: 20

rooms:
  - label: living room
    min: [0, 0]
    max: [6, 5]
    height: 2.6
    floor: {color: "#9a6b43", texture: {kind: wood, color2: "#6e4427", scale: 0.12, contrast: 0.5}}
    ceiling: "#f2f0ea"
    walls: {color: "#d8cbb0", texture: {kind: noise, color2: "#a89878", scale: 0.04, contrast: 0.45}}
    wall_materials:
      north: {color: "#f4f4f2"}                      # texture-less: stereo and motion find nothing here
      south: {color: "#c9d3c0", texture: {kind: stripes, color2: "#9fae95", scale: 0.08, contrast: 0.4}}

furniture:
  # Sofa against the east wall, facing the robot: seat and backrest.
  - {id: sofa_seat, label: sofa, center: [5.45, 2.8], size: [0.9, 2.0, 0.45],
     material: {color: "#5a2e2a", texture: {kind: noise, color2: "#3b1c1a", scale: 0.02, contrast: 0.3}}}
  - {id: sofa_back, label: sofa, center: [5.85, 2.8], size: [0.2, 2.0, 0.9],
     material: {color: "#5a2e2a", texture: {kind: noise, color2: "#3b1c1a", scale: 0.02, contrast: 0.3}}}
  # Coffee table in front of the sofa (hides part of the seated person's legs).
  - {id: table, label: table, center: [4.3, 2.2], size: [0.9, 0.5, 0.4],
     material: {color: "#7b5434", texture: {kind: wood, color2: "#4f331d", scale: 0.06}}}
  - {id: shelf, label: shelf, center: [5.8, 4.5], size: [0.35, 0.9, 1.9],
     material: {color: "#3f3f46", texture: {kind: checker, color2: "#b8a27c", scale: 0.3, contrast: 0.6}}}
  - {id: plant_pot, label: plant, shape: cylinder, center: [5.5, 1.3], size: [0.4, 0.4, 0.4],
     material: "#8a4b2a"}
  - {id: plant, label: plant, shape: cylinder, center: [5.5, 1.3, 0.4], size: [0.7, 0.7, 0.9],
     material: {color: "#2f6b2a", texture: {kind: noise, color2: "#163d12", scale: 0.03, contrast: 0.7}}}
  # Poster on the east wall above the sofa, its picture facing into the room (-x).
  - {id: poster, label: poster, center: [5.99, 3.1, 1.2], size: [0.02, 0.6, 0.8], image_face: -x,
     material: {texture: {kind: image, image: textures/poster_mountains.png}}}

people:
  # Walks across in front of the robot (about 2.5 m away) while talking, waits facing it,
  # walks back out of view.
  - id: walker
    height: 1.80
    shirt: {color: "#2f5fa8", texture: {kind: stripes, color2: "#e8e8e8", scale: 0.04, contrast: 0.5}}
    trousers: "#2b2b33"
    path:
      - {t: 0.0, at: [3.0, 0.6], yaw_deg: 90}
      - {t: 1.5, at: [3.0, 0.6]}
      - {t: 4.5, at: [3.4, 3.5]}
      - {t: 5.5, at: [3.4, 3.5], yaw_deg: -160}      # turns toward the robot
      - {t: 9.0, at: [3.4, 3.5], yaw_deg: -160}
      - {t: 9.6, at: [3.4, 3.5], yaw_deg: -90}
      - {t: 12.5, at: [3.5, 0.8]}
    head:
      - {t: 0, yaw_deg: 0}
      - {t: 4.5, yaw_deg: 0}
      - {t: 5.5, look_at: robot}
      - {t: 9.0, look_at: robot}
      - {t: 9.6, yaw_deg: 0}
    voice: {espeak: en, pitch: 40, speed: 160, level_db: 62}
    speech:
      - {start: 2.0, end: 5.0, text: "Hello robot, can you see me walking past the table?"}
      - {start: 9.5, end: 12.5, text: "I will be right back, please wait for me here."}
  # Sits on the sofa the whole time and talks later on, looking at the robot.
  - id: sitter
    height: 1.65
    shoulder_width: 0.40
    hair: "#6b4a2b"
    shirt: "#c23b3b"
    trousers: "#3d4a5c"
    path:
      - {t: 0, at: [5.35, 2.5], yaw_deg: 180, posture: sitting}   # on the seat, thighs forward
    head:
      - {t: 0, yaw_deg: -30, pitch_deg: 10}            # reading something to the side
      - {t: 12.5, yaw_deg: -30, pitch_deg: 10}
      - {t: 13.5, look_at: robot}
    voice: {espeak: en+f3, pitch: 65, speed: 150, level_db: 60}
    speech:
      - {start: 14.0, end: 16.5, text: "Could you bring me the remote control from the shelf?"}
      - {start: 17.5, end: 19.5, text: "Thank you, that is very kind."}

lighting:
  ambient: 0.35
  direction: [0.3, 0.2, -1.0]
  gain: [[0, 1.0], [10.5, 1.0], [11.0, 0.45], [13.0, 0.45], [13.5, 1.0]]   # lights dim, 11-13 s

room_noise_db: 30

robot:
  path:
    - {t: 0, at: [0.8, 2.5], yaw_deg: 10}              # standing still, facing east (a little north)
  mounts:
    xtion: {position: [0.05, 0, 1.1], pitch_deg: 8}
    microphones: {position: [0.05, 0, 1.1]}
  microphone_spacing: 0.1475
  ego_noise_db: 40
