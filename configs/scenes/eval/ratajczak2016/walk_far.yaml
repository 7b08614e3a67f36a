# Table II evaluation, room B: one person walks across the far end of the room, 4.5 m from the
# robot (the whole body in view, about a sixth of the image height), turns, and walks back.
# Silent. The camera sees the whole room width at that distance, so the person stays in view.
# Idle behaviour on (docs/scenes.md): the default gestures, fidgets, glances and weight shifts.
name: walk_far
base: room_b.yaml
seed: 102
duration: 12

people:
  - id: walker
    idle: true
    height: 1.72
    hair: "#2a1a10"
    shirt: "#c0392b"
    trousers: "#22252e"
    path:
      - {t: 0.0, at: [5.2, 0.7], yaw_deg: 90}
      - {t: 0.6, at: [5.2, 0.7]}
      - {t: 5.2, at: [5.2, 4.8]}                     # right to left at about 0.9 m/s
      - {t: 5.8, at: [5.2, 4.8], yaw_deg: 180}
      - {t: 6.6, at: [5.2, 4.8], yaw_deg: 180}
      - {t: 7.2, at: [5.2, 4.8], yaw_deg: -90}
      - {t: 11.8, at: [5.2, 0.7]}
    head:
      - {t: 0, yaw_deg: 0}
      - {t: 5.6, yaw_deg: 0}
      - {t: 6.0, look_at: robot}
      - {t: 6.6, look_at: robot}
      - {t: 7.0, yaw_deg: 0}
