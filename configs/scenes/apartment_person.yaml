# The apartment of apartment.yaml with its resident in front of the robot in every room
# (system 4 with people, the gist place recognition paper's Table 1, §5: the view is partly
# blocked, and the place must still be recognized or rejected). Everything else is inherited
# through `base:`. She stands facing the robot while it looks around: in the living room and
# the dining room about 1.2 m in front of it, in the kitchen and the narrow hallway 0.8 m in
# front, where she hides most of the view, as in the paper. Between rooms she walks ahead of
# the robot through the doors, never nearer to it than 0.6 m:
#   0-9 s    living room, 1.3 m in front when the look-around ends, then ahead through D1 and D3;
#   20-52 s  kitchen: waits at the far side (the robot walks up to her), steps up to 0.8 m,
#            says "This is the kitchen.", walks round behind the robot while it looks north
#            and stands 0.8 m in front when it looks west again;
#   54-66 s  hallway: ahead through D3, waits 0.8 m in front where the robot stops and turns
#            to D2, says "This is the hallway.";
#   66-89 s  dining room: ahead through D2, 1.2 m in front when the robot looks south (it then
#            drives toward her, so she steps west) and in front when it turns west;
#   89-120 s living room: ahead through D4, 1.4 m in front at the end of the tour.
# Schema: docs/scenes.md.
base: apartment.yaml
name: apartment_person
seed: 6

people:
  - id: resident
    height: 1.70
    hair: "#3a2616"
    shirt: {color: "#c8553d", texture: {kind: stripes, color2: "#f2e8cf", scale: 0.05, contrast: 0.5}}
    trousers: "#2d3142"
    # Turns of more than 180 degrees are split into keys; yaw is the body's facing.
    path:
      - {t: 0, at: [4.26, 2.54], yaw_deg: -165}     # living room: 1.3 m ahead at robot yaw 15
      - {t: 9.2, at: [4.26, 2.54], yaw_deg: -165}
      - {t: 9.6, at: [4.26, 2.54], yaw_deg: -70}
      - {t: 10.0, at: [4.26, 2.54], yaw_deg: 30}
      - {t: 11.0, at: [5.05, 3.0]}                   # through D1, ahead of the robot
      - {t: 12.0, at: [5.8, 3.0]}
      - {t: 14.5, at: [5.8, 4.5]}
      - {t: 16.5, at: [7.2, 4.5]}                    # through D3
      - {t: 20.5, at: [9.3, 4.7], yaw_deg: 5}        # kitchen, far side
      - {t: 21.2, at: [9.3, 4.7], yaw_deg: 95}
      - {t: 22.0, at: [9.3, 4.7], yaw_deg: 180}
      - {t: 28.5, at: [9.3, 4.7], yaw_deg: 180}
      - {t: 29.5, at: [8.97, 4.71], yaw_deg: -165}   # 0.8 m in front of the robot from 30 s
      - {t: 34.0, at: [8.97, 4.71], yaw_deg: -165}
      - {t: 34.4, at: [8.97, 4.71], yaw_deg: -100}
      - {t: 35.5, at: [8.89, 4.10]}                  # round behind the robot, 0.8 m off
      - {t: 36.6, at: [8.41, 3.73]}
      - {t: 37.7, at: [7.80, 3.81]}
      - {t: 38.6, at: [7.45, 4.23], yaw_deg: 130}
      - {t: 39.2, at: [7.45, 4.23], yaw_deg: 20}     # 0.8 m in front at robot yaw -160
      - {t: 51.3, at: [7.45, 4.23], yaw_deg: 20}
      - {t: 51.9, at: [7.45, 4.23], yaw_deg: 163}
      - {t: 53.1, at: [6.55, 4.5]}                   # through D3, ahead of the robot
      - {t: 54.3, at: [5.95, 5.05]}
      - {t: 56.2, at: [5.59, 6.87], yaw_deg: 101}    # hallway: 0.8 m in front at 64 s
      - {t: 56.7, at: [5.59, 6.87], yaw_deg: 10}
      - {t: 57.2, at: [5.59, 6.87], yaw_deg: -80}
      - {t: 65.2, at: [5.59, 6.87], yaw_deg: -80}
      - {t: 65.6, at: [5.59, 6.87], yaw_deg: -133}
      - {t: 66.4, at: [5.05, 6.3]}                   # through D2, ahead of the robot
      - {t: 67.4, at: [4.5, 5.7]}
      - {t: 68.9, at: [3.99, 4.92], yaw_deg: -123}   # dining room: 1.2 m in front at robot yaw -100
      - {t: 69.4, at: [3.99, 4.92], yaw_deg: -20}
      - {t: 69.9, at: [3.99, 4.92], yaw_deg: 80}
      - {t: 84.0, at: [3.99, 4.92], yaw_deg: 80}
      - {t: 84.4, at: [3.99, 4.92], yaw_deg: 172}
      - {t: 85.6, at: [3.0, 5.05], yaw_deg: 172}     # out of its way, 1.2 m in front at yaw 180
      - {t: 86.4, at: [3.0, 5.05], yaw_deg: 2}
      - {t: 88.8, at: [3.0, 5.05], yaw_deg: 2}
      - {t: 89.3, at: [3.0, 5.05], yaw_deg: -168}
      - {t: 90.8, at: [1.6, 4.75]}                   # ahead of the robot through D4
      - {t: 91.6, at: [1.6, 4.1]}
      - {t: 93.8, at: [2.7, 3.0]}
      - {t: 95.3, at: [4.4, 3.0], yaw_deg: 0}        # living room: 1.4 m in front at 110 s
      - {t: 95.8, at: [4.4, 3.0], yaw_deg: 90}
      - {t: 96.3, at: [4.4, 3.0], yaw_deg: 170}
    head:
      - {t: 0, look_at: robot}
      - {t: 9.2, look_at: robot}
      - {t: 9.6, yaw_deg: 0}
      - {t: 20.5, yaw_deg: 0}
      - {t: 22.0, look_at: robot}
      - {t: 34.0, look_at: robot}
      - {t: 34.4, yaw_deg: 0}
      - {t: 38.6, yaw_deg: 0}
      - {t: 39.2, look_at: robot}
      - {t: 51.3, look_at: robot}
      - {t: 51.9, yaw_deg: 0}
      - {t: 56.2, yaw_deg: 0}
      - {t: 57.2, look_at: robot}
      - {t: 65.2, look_at: robot}
      - {t: 65.6, yaw_deg: 0}
      - {t: 68.9, yaw_deg: 0}
      - {t: 69.9, look_at: robot}
      - {t: 84.0, look_at: robot}
      - {t: 84.4, yaw_deg: 0}
      - {t: 85.6, yaw_deg: 0}
      - {t: 86.4, look_at: robot}
      - {t: 88.8, look_at: robot}
      - {t: 89.3, yaw_deg: 0}
      - {t: 95.3, yaw_deg: 0}
      - {t: 96.3, look_at: robot}
    voice: {espeak: en+f4, pitch: 55, speed: 150}
    speech:
      - {start: 31.0, end: 33.5, text: "This is the kitchen."}
      - {start: 61.0, end: 63.5, text: "This is the hallway."}
      - {start: 80.0, end: 82.5, text: "This is the dining room."}
      - {start: 111.0, end: 113.5, text: "And this is the living room."}
