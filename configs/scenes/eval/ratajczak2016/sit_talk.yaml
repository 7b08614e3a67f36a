# Table II evaluation, room B: one person sits in the armchair 2.6 m in front of the robot (a
# little to the right) and talks to it in three utterances, turning the head between them
# (to the robot, down to the side, back). Beyond that, only the default idle behaviour moves
# the body (docs/scenes.md): gestures while talking, a rare fidget, glances.
name: sit_talk
base: room_b.yaml
seed: 103
duration: 12

people:
  - id: sitter
    idle: true
    height: 1.70
    shoulder_width: 0.42
    hair: "#6b4a2b"
    shirt: {color: "#2e7d4f", texture: {kind: stripes, color2: "#10301e", scale: 0.03, contrast: 0.6}}
    trousers: "#3d4a5c"
    path:
      - {t: 0, at: [3.2, 2.1], yaw_deg: 180, posture: sitting}
    head:
      - {t: 0, look_at: robot}
      - {t: 3.5, look_at: robot}
      - {t: 4.2, yaw_deg: -45, pitch_deg: 20}        # looks down to the side
      - {t: 6.0, yaw_deg: -45, pitch_deg: 20}
      - {t: 6.8, look_at: robot}
      - {t: 9.5, look_at: robot}
      - {t: 10.0, yaw_deg: 30}
    voice: {espeak: en+f3, pitch: 65, speed: 150, level_db: 60}
    speech:
      - {start: 0.5, end: 3.5, text: "Hello robot, I am sitting in the armchair over here."}
      - {start: 6.5, end: 9.0, text: "Could you tell me what time it is?"}
      - {start: 10.2, end: 11.8, text: "Thank you very much."}
