# One person standing in front of the robot's Bumblebee (1.2 m up), for the System 2 benchmark
# (tests/bench/aguirre_bench.py): per-frame latency of configs/aguirre_interest.yaml with 1, 3
# and 5 people detected and tracked. Everyone faces the robot (a face confirms a person) at
# 2.2-3.2 m, at angles 0, -11, +11, +20, -22 degrees (the first n of them), staggered in depth so
# that no one hides another's face. They stand still (a walker faces the way they walk, and a
# face turned away confirms no one); at 2 s all but the first turn their heads 15-20 degrees off
# the robot and back at 3 s, so a recording of 3 s loops without a jump.
# The hall of configs/scenes/approach.yaml without the poster and the brick wall behind the
# people (its repeating pattern gives false matches that join people in the plan view).
# Schema: docs/scenes.md.
#
# The robot stands at (2, 5) facing +x: a person at distance d and angle a (left positive)
# stands at (2 + d cos a, 5 + d sin a).
name: aguirre_bench_1
seed: 2
duration: 3

rooms:
  - label: hall
    min: [0, 0]
    max: [14, 10]
    height: 3.5
    floor: {color: "#8c8a84", texture: {kind: noise, color2: "#5f5d58", scale: 0.03, contrast: 0.5}}
    ceiling: "#e8e8e4"
    walls: {color: "#c8c0b0", texture: {kind: noise, color2: "#8e8676", scale: 0.05, contrast: 0.5}}

furniture:
  - {id: pillar1, label: pillar, shape: cylinder, center: [8.5, 2.5], size: [0.5, 0.5, 3.5],
     material: {color: "#bdb8ad", texture: {kind: stripes, color2: "#77736b", scale: 0.1}}}
  - {id: pillar2, label: pillar, shape: cylinder, center: [8.5, 7.5], size: [0.5, 0.5, 3.5],
     material: {color: "#bdb8ad", texture: {kind: stripes, color2: "#77736b", scale: 0.1}}}
  - {id: bench, label: bench, center: [11, 5], size: [2.0, 0.5, 0.45],
     material: {color: "#6b4a2e", texture: {kind: wood, color2: "#42301c", scale: 0.05}}}

people:
  # 2.4 m at +0 degrees
  - id: anna
    height: 1.68
    hair: "#2a1a10"
    shirt: {color: "#d0413c", texture: {kind: checker, color2: "#f0e6d8", scale: 0.05, contrast: 0.5}}
    trousers: "#22252e"
    path:
      - {t: 0, at: [4.40, 5.00], yaw_deg: -180}
    head:
      - {t: 0, look_at: robot}
      - {t: 1.0, look_at: robot}
      - {t: 2.0, look_at: robot, yaw_deg: 0}
      - {t: 3.0, look_at: robot}

room_noise_db: 38

robot:
  path:
    - {t: 0, at: [2, 5], yaw_deg: 0}
  mounts:
    bumblebee: {position: [0.1, 0, 1.2]}
