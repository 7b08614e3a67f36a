# System 3 hit-rate evaluation, viewpoint: the office from the south-west corner, facing the desk
# and the door.
name: frintrop_office_north
base: office_base.yaml
seed: 44

robot:
  path:
    - {t: 0, at: [1.7, 1.3], yaw_deg: 45}
