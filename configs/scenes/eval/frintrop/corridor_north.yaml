# System 3 hit-rate evaluation, viewpoint: the corridor from its south end, looking north
# (extinguisher, bench, door leaf, exit sign, tape, bin).
name: frintrop_corridor_north
base: office_base.yaml
seed: 45

robot:
  path:
    - {t: 0, at: [6.1, -2.0], yaw_deg: 90}
