# System 3 hit-rate evaluation, viewpoint: the office from the north, facing the south wall
# (warning sign, chairs, bin, box).
name: frintrop_office_south
base: office_base.yaml
seed: 42

robot:
  path:
    - {t: 0, at: [2.2, 2.9], yaw_deg: -70}
