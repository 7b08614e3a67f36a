# A four-room apartment for system 4 (gist-based place recognition): living room, hallway,
# dining room and kitchen as adjacent rectangles joined by open doors, each room with its own
# furniture and wall and floor textures. The robot makes a home tour through every room,
# turning on the spot to look around in each; a pan-tilt color camera at 1.4 m and a SICK 3D
# scanner at 0.7 m. apartment_rearranged.yaml and apartment_person.yaml start from this file
# (`base:`). Schema: docs/scenes.md.
#
#  y=8.1 +---------------+ +----+ +------------+
#        |  dining room  | |    | |            |
#        |               D2  h  | |  kitchen   |
#  y=4.6 +------D4-------+ |  a D3             |
#  y=4.5 +------D4-------+ |  l | +------------+ y=3
#        |  living room  D1  l  |
#        |               | |  w |
#    y=0 +---------------+ +-D5-+
#       x=0            x=5 x=5.1 x=6.5, 6.6   x=10.2
# D1-D4 open doors, D5 the closed front door. Neighbouring rooms are 0.1 m apart, the
# thickness of the generated walls, so that their two walls coincide (docs/scenes.md).
# The doors' openings: D1 y 2.5-3.5, D2 y 5.6-6.6, D3 y 4.0-5.0, D4 x 1.0-2.2, D5 x 5.3-6.3.
name: apartment
seed: 4
duration: 120

rooms:
  - label: living room
    min: [0, 0]
    max: [5, 4.5]
    height: 2.6
    floor: {color: "#a0704a", texture: {kind: wood, color2: "#6b4529", scale: 0.15, contrast: 0.5}}
    ceiling: "#f3f1ec"
    walls: {color: "#e0cfa8", texture: {kind: noise, color2: "#b9a57c", scale: 0.05, contrast: 0.4}}
    doors:
      - {wall: east, offset: 1.0, width: 1.0, height: 2.05}    # D1
      - {wall: north, offset: 1.0, width: 1.2, height: 2.05}   # D4
  - label: hallway
    min: [5.1, 0]
    max: [6.5, 8.1]
    height: 2.6
    floor: {color: "#c8c2b6", texture: {kind: checker, color2: "#7d776c", scale: 0.3, contrast: 0.5}}
    ceiling: "#f3f1ec"
    walls: {color: "#b7c4cf", texture: {kind: stripes, color2: "#8c9aa6", scale: 0.1, contrast: 0.4}}
    doors:
      # D5, the front door, closed: seen from inside facing south the left end is east.
      - {wall: south, offset: 0.2, width: 1.0, height: 2.05, open: false,
         material: {color: "#5c3b24", texture: {kind: wood, color2: "#3a2415", scale: 0.04}}}
  - label: dining room
    min: [0, 4.6]
    max: [5, 8.1]
    height: 2.6
    floor: {color: "#6e4a30", texture: {kind: wood, color2: "#47301e", scale: 0.1, contrast: 0.4}}
    ceiling: "#f3f1ec"
    walls: {color: "#9fb58d", texture: {kind: stripes, color2: "#e6e1cf", scale: 0.06, contrast: 0.5}}
    doors:
      - {wall: east, offset: 1.5, width: 1.0, height: 2.05}    # D2
  - label: kitchen
    min: [6.6, 3]
    max: [10.2, 8.1]
    height: 2.6
    floor: {color: "#d9d6cf", texture: {kind: checker, color2: "#3a3a3a", scale: 0.4, contrast: 0.7}}
    ceiling: "#ffffff"
    walls: {color: "#f0f0ea", texture: {kind: checker, color2: "#c7d3d8", scale: 0.15, contrast: 0.3}}
    doors:
      # D3: seen from inside facing west, the left end is the south end.
      - {wall: west, offset: 1.0, width: 1.0, height: 2.05}

furniture:
  # Living room: sofa (seat, back), coffee table, TV on a stand, bookshelf, armchair.
  - {id: sofa_seat, label: sofa, center: [0.5, 2.0], size: [0.9, 2.0, 0.45],
     material: {color: "#3e5a7a", texture: {kind: noise, color2: "#263a52", scale: 0.02, contrast: 0.3}}}
  - {id: sofa_back, label: sofa, center: [0.1, 2.0], size: [0.2, 2.0, 0.9],
     material: {color: "#3e5a7a", texture: {kind: noise, color2: "#263a52", scale: 0.02, contrast: 0.3}}}
  - {id: coffee_table, label: table, center: [2.2, 1.5], size: [1.0, 0.6, 0.4],
     material: {color: "#4a3422", texture: {kind: wood, color2: "#2c1e12", scale: 0.05}}}
  - {id: tv_stand, label: cabinet, center: [4.75, 1.2], size: [0.5, 1.4, 0.5], material: "#2a2a2a"}
  - {id: tv, label: tv, center: [4.85, 1.2, 0.5], size: [0.08, 1.2, 0.7], material: {color: "#0a0a0c", reflectance: 0.1}}
  - {id: bookshelf, label: shelf, center: [2.5, 0.2], size: [1.2, 0.35, 1.8],
     material: {color: "#7a5a3a", texture: {kind: checker, color2: "#b84a3a", scale: 0.25, contrast: 0.6}}}
  - {id: armchair, label: chair, center: [3.8, 3.8], size: [0.8, 0.8, 0.8], yaw_deg: -30,
     material: {color: "#9a3b2f", texture: {kind: noise, color2: "#5e2019", scale: 0.02, contrast: 0.3}}}
  # Hallway (narrow): coat rack, shoe cabinet.
  - {id: coat_rack, label: coat rack, shape: cylinder, center: [6.2, 7.7], size: [0.4, 0.4, 1.8],
     material: {color: "#3b2b1f", texture: {kind: stripes, color2: "#8a6a4a", scale: 0.05}}}
  - {id: shoe_cabinet, label: cabinet, center: [5.3, 1.0], size: [0.4, 1.0, 1.0], material: "#e8e4dc"}
  # Dining room: table, four chairs, sideboard, plant.
  - {id: dining_table, label: table, center: [2.5, 6.4], size: [1.8, 0.9, 0.75],
     material: {color: "#8a5a34", texture: {kind: wood, color2: "#5a381e", scale: 0.06}}}
  - {id: chair1, label: chair, center: [1.9, 5.7], size: [0.45, 0.45, 0.9], material: "#5a381e"}
  - {id: chair2, label: chair, center: [3.1, 5.7], size: [0.45, 0.45, 0.9], material: "#5a381e"}
  - {id: chair3, label: chair, center: [1.9, 7.1], size: [0.45, 0.45, 0.9], yaw_deg: 180, material: "#5a381e"}
  - {id: chair4, label: chair, center: [3.1, 7.1], size: [0.45, 0.45, 0.9], yaw_deg: 180, material: "#5a381e"}
  - {id: sideboard, label: cabinet, center: [0.25, 6.4], size: [0.45, 1.6, 0.9],
     material: {color: "#d8c8a8", texture: {kind: wood, color2: "#a8906a", scale: 0.08, contrast: 0.3}}}
  - {id: dining_plant, label: plant, shape: cylinder, center: [4.6, 7.7], size: [0.5, 0.5, 1.2],
     material: {color: "#2f6b2a", texture: {kind: noise, color2: "#163d12", scale: 0.03, contrast: 0.7}}}
  # Kitchen: counters along the north and east walls, fridge, small table, bin.
  - {id: counter_north, label: counter, center: [8.4, 7.8], size: [3.4, 0.6, 0.9],
     material: {color: "#e9e6df", texture: {kind: noise, color2: "#9b978e", scale: 0.01, contrast: 0.4}}}
  - {id: counter_east, label: counter, center: [9.9, 5.2], size: [0.6, 2.4, 0.9],
     material: {color: "#e9e6df", texture: {kind: noise, color2: "#9b978e", scale: 0.01, contrast: 0.4}}}
  - {id: fridge, label: fridge, center: [9.85, 3.45], size: [0.7, 0.7, 1.85], material: {color: "#f7f7f7", reflectance: 0.8}}
  - {id: kitchen_table, label: table, center: [7.8, 6.3], size: [0.8, 0.8, 0.75], material: "#c9a97a"}
  - {id: kitchen_bin, label: bin, shape: cylinder, center: [7.0, 3.3], size: [0.3, 0.3, 0.5], material: "#b0b4b8"}

lighting:
  ambient: 0.35
  direction: [0.2, 0.3, -1.0]

room_noise_db: 32

# The tour: about 0.4 m/s, 90-degree turns in 3-4 s (each turn under 180 degrees, so the
# interpolation goes the intended way round); the look-arounds face the rooms' diagonals,
# where the camera sees the most of a room.
robot:
  path:
    - {t: 0, at: [3.0, 2.2], yaw_deg: 135}     # living room: look around (diagonals)
    - {t: 3, at: [3.0, 2.2], yaw_deg: -135}
    - {t: 6, at: [3.0, 2.2], yaw_deg: -45}
    - {t: 9, at: [3.0, 2.2], yaw_deg: 45}
    - {t: 13, at: [4.3, 3.0], yaw_deg: 0}
    - {t: 16, at: [5.8, 3.0]}                  # through D1 into the hallway
    - {t: 19, at: [5.8, 3.0], yaw_deg: 90}
    - {t: 22, at: [5.8, 4.5]}
    - {t: 25, at: [5.8, 4.5], yaw_deg: 0}
    - {t: 30, at: [8.2, 4.5]}                  # through D3 into the kitchen: look around
    - {t: 34, at: [8.2, 4.5], yaw_deg: 45}
    - {t: 38, at: [8.2, 4.5], yaw_deg: 135}
    - {t: 42, at: [8.2, 4.5], yaw_deg: -135}
    - {t: 46, at: [8.2, 4.5], yaw_deg: -45}
    - {t: 49, at: [8.2, 4.5], yaw_deg: -135}
    - {t: 52, at: [8.2, 4.5], yaw_deg: 180}
    - {t: 57, at: [5.8, 4.5]}                  # back into the hallway
    - {t: 60, at: [5.8, 4.5], yaw_deg: 90}
    - {t: 64, at: [5.8, 6.1]}
    - {t: 67, at: [5.8, 6.1], yaw_deg: 180}
    - {t: 71, at: [4.2, 6.1]}                  # through D2 into the dining room: look around
    - {t: 75, at: [4.2, 6.1], yaw_deg: 135}
    - {t: 79, at: [4.2, 6.1], yaw_deg: -135}
    - {t: 83, at: [4.2, 6.1], yaw_deg: -90}
    - {t: 86, at: [4.2, 5.1]}
    - {t: 89, at: [4.2, 5.1], yaw_deg: 180}
    - {t: 95, at: [1.6, 5.1]}
    - {t: 98, at: [1.6, 5.1], yaw_deg: -90}
    - {t: 102, at: [1.6, 3.6]}                 # through D4 back into the living room
    - {t: 106, at: [1.6, 3.6], yaw_deg: 0}
    - {t: 110, at: [3.0, 3.0]}
    - {t: 114, at: [3.0, 3.0], yaw_deg: 90}
  mounts:
    pantilt: {position: [0.1, 0, 1.4]}
    sick3d: {position: [0.2, 0, 0.7]}
  ego_noise_db: 40
