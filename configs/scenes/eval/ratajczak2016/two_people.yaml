# Table II evaluation, room B: two people. One stands 2 m ahead, a little to the left, facing
# the robot and talking; the other walks back and forth behind, 3.7 m away, passing behind the
# talker (occluded for a moment) and out of view to the right.
# Idle behaviour on (docs/scenes.md): the default gestures, fidgets, glances and weight shifts.
name: two_people
base: room_b.yaml
seed: 106
duration: 14

people:
  - id: talker
    idle: true
    height: 1.65
    shoulder_width: 0.40
    hair: "#8a3a1a"
    shirt: "#f2c230"
    trousers: "#1f2f4f"
    path:
      - {t: 0, at: [2.6, 3.4], yaw_deg: -160}
    head:
      - {t: 0, look_at: robot}
      - {t: 6.0, look_at: robot}
      - {t: 6.8, yaw_deg: -40}                       # glances at the walker
      - {t: 8.5, yaw_deg: -40}
      - {t: 9.2, look_at: robot}
    voice: {espeak: en+f2, pitch: 60, speed: 150, level_db: 60}
    speech:
      - {start: 1.0, end: 5.5, text: "This is my friend, he is looking for his keys."}
      - {start: 9.5, end: 13.5, text: "Have you seen a set of keys on the table?"}
  - id: walker
    idle: true
    height: 1.85
    hair: "#0e0e10"
    shirt: {color: "#d0413c", texture: {kind: checker, color2: "#f0e6d8", scale: 0.05, contrast: 0.5}}
    trousers: "#2b2b2b"
    path:
      - {t: 0, at: [4.4, 4.0], yaw_deg: -90}
      - {t: 0.5, at: [4.4, 4.0]}
      - {t: 4.5, at: [4.4, 0.7]}
      - {t: 5.0, at: [4.4, 0.7], yaw_deg: 180}       # turns round (in two halves)
      - {t: 5.5, at: [4.4, 0.7], yaw_deg: 90}
      - {t: 9.5, at: [4.4, 4.0]}
      - {t: 10.0, at: [4.4, 4.0], yaw_deg: 180}
      - {t: 10.5, at: [4.4, 4.0], yaw_deg: -90}
      - {t: 13.8, at: [4.4, 1.3]}
