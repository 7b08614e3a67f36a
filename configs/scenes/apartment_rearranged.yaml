# The apartment of apartment.yaml with its furniture rearranged, for system 4's robustness to
# changes: same rooms, textures, tour and mounts (inherited through `base:`), but the sofa,
# bookshelf, coffee table and armchair of the living room, the dining table, chairs and
# sideboard, the kitchen table and the coat rack have moved or turned. `replace_furniture`
# drops the base's list, so the pieces that stay where they were are listed again.
# Schema: docs/scenes.md.
base: apartment.yaml
name: apartment_rearranged
seed: 5
replace_furniture: true

furniture:
  # Living room: sofa moved from the west to the south wall, bookshelf to the west wall.
  - {id: sofa_seat, label: sofa, center: [2.0, 0.55], size: [2.0, 0.9, 0.45],
     material: {color: "#3e5a7a", texture: {kind: noise, color2: "#263a52", scale: 0.02, contrast: 0.3}}}
  - {id: sofa_back, label: sofa, center: [2.0, 0.1], size: [2.0, 0.2, 0.9],
     material: {color: "#3e5a7a", texture: {kind: noise, color2: "#263a52", scale: 0.02, contrast: 0.3}}}
  - {id: coffee_table, label: table, center: [2.0, 1.45], size: [1.0, 0.6, 0.4], yaw_deg: 10,
     material: {color: "#4a3422", texture: {kind: wood, color2: "#2c1e12", scale: 0.05}}}
  - {id: tv_stand, label: cabinet, center: [4.75, 1.2], size: [0.5, 1.4, 0.5], material: "#2a2a2a"}
  - {id: tv, label: tv, center: [4.85, 1.2, 0.5], size: [0.08, 1.2, 0.7], material: {color: "#0a0a0c", reflectance: 0.1}}
  - {id: bookshelf, label: shelf, center: [0.2, 2.0], size: [0.35, 1.2, 1.8],
     material: {color: "#7a5a3a", texture: {kind: checker, color2: "#b84a3a", scale: 0.25, contrast: 0.6}}}
  - {id: armchair, label: chair, center: [0.6, 3.8], size: [0.8, 0.8, 0.8], yaw_deg: 45,
     material: {color: "#9a3b2f", texture: {kind: noise, color2: "#5e2019", scale: 0.02, contrast: 0.3}}}
  # Hallway: the coat rack moved to the west side.
  - {id: coat_rack, label: coat rack, shape: cylinder, center: [5.35, 7.7], size: [0.4, 0.4, 1.8],
     material: {color: "#3b2b1f", texture: {kind: stripes, color2: "#8a6a4a", scale: 0.05}}}
  - {id: shoe_cabinet, label: cabinet, center: [5.3, 1.0], size: [0.4, 1.0, 1.0], material: "#e8e4dc"}
  # Dining room: table turned by 90 degrees with its chairs; sideboard to the north wall.
  - {id: dining_table, label: table, center: [2.2, 6.7], size: [1.8, 0.9, 0.75], yaw_deg: 90,
     material: {color: "#8a5a34", texture: {kind: wood, color2: "#5a381e", scale: 0.06}}}
  - {id: chair1, label: chair, center: [1.4, 6.3], size: [0.45, 0.45, 0.9], yaw_deg: -90, material: "#5a381e"}
  - {id: chair2, label: chair, center: [1.4, 7.1], size: [0.45, 0.45, 0.9], yaw_deg: -90, material: "#5a381e"}
  - {id: chair3, label: chair, center: [3.0, 6.3], size: [0.45, 0.45, 0.9], yaw_deg: 90, material: "#5a381e"}
  - {id: chair4, label: chair, center: [3.0, 7.1], size: [0.45, 0.45, 0.9], yaw_deg: 90, material: "#5a381e"}
  - {id: sideboard, label: cabinet, center: [3.0, 7.85], size: [1.6, 0.45, 0.9],
     material: {color: "#d8c8a8", texture: {kind: wood, color2: "#a8906a", scale: 0.08, contrast: 0.3}}}
  - {id: dining_plant, label: plant, shape: cylinder, center: [4.6, 7.7], size: [0.5, 0.5, 1.2],
     material: {color: "#2f6b2a", texture: {kind: noise, color2: "#163d12", scale: 0.03, contrast: 0.7}}}
  # Kitchen: the small table moved and turned.
  - {id: counter_north, label: counter, center: [8.4, 7.8], size: [3.4, 0.6, 0.9],
     material: {color: "#e9e6df", texture: {kind: noise, color2: "#9b978e", scale: 0.01, contrast: 0.4}}}
  - {id: counter_east, label: counter, center: [9.9, 5.2], size: [0.6, 2.4, 0.9],
     material: {color: "#e9e6df", texture: {kind: noise, color2: "#9b978e", scale: 0.01, contrast: 0.4}}}
  - {id: fridge, label: fridge, center: [9.85, 3.45], size: [0.7, 0.7, 1.85], material: {color: "#f7f7f7", reflectance: 0.8}}
  - {id: kitchen_table, label: table, center: [8.8, 6.1], size: [0.8, 0.8, 0.75], yaw_deg: 20, material: "#c9a97a"}
  - {id: kitchen_bin, label: bin, shape: cylinder, center: [7.0, 3.3], size: [0.3, 0.3, 0.5], material: "#b0b4b8"}
