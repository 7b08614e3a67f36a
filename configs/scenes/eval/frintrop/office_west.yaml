# System 3 hit-rate evaluation, viewpoint: the office from the east, facing the west wall (poster,
# cabinet, box).
name: frintrop_office_west
base: office_base.yaml
seed: 43

robot:
  path:
    - {t: 0, at: [4.5, 2.0], yaw_deg: 160}
