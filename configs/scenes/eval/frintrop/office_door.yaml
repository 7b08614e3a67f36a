# System 3 hit-rate evaluation, viewpoint: the office from the west, facing the open door (as
# configs/scenes/office_corridor.yaml).
name: frintrop_office_door
base: office_base.yaml
seed: 41

robot:
  path:
    - {t: 0, at: [1.0, 2.3], yaw_deg: 0}
