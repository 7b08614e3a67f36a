# The training tour of system 4 (gist place recognition, §5 of the paper: "images captured from
# the robot viewpoint at those locations by panning the camera about 90-120 degrees"): the
# apartment of apartment.yaml (`base:`: same rooms, furniture, textures and mounts) seen from
# 20 viewpoints none of which the home tour of apartment.yaml stands at (each at least 0.6 m
# from its stops, most 0.8 m or more). At each viewpoint the robot turns 120 degrees on the spot in
# 6 s (20 deg/s; the camera stays straight ahead, so the turn is the pan), then jumps to the
# next viewpoint in 0.2 s: the frames of those jumps are no viewpoint's and
# tests/systems/biron_places_dataset.py drops them (it keeps the frames between two keys of
# the same position). Viewpoints 0-15 (four per room, from its corners or middle, facing into
# the room) train the classifier; 16-19 (one per room) are held out for the rejection
# perceptron. Schema: docs/scenes.md.
base: apartment.yaml
name: apartment_train
seed: 8
duration: 124

robot:
  path:
    - {t: 0, at: [1.3, 0.8], yaw_deg: -15}          # train  0: living room, SW corner, facing NE
    - {t: 6, at: [1.3, 0.8], yaw_deg: 105}
    - {t: 6.2, at: [4.0, 0.8], yaw_deg: 75}         # train  1: living room, SE, facing NW
    - {t: 12.2, at: [4.0, 0.8], yaw_deg: -165}
    - {t: 12.4, at: [0.8, 4.0], yaw_deg: -105}      # train  2: living room, NW, facing SE
    - {t: 18.4, at: [0.8, 4.0], yaw_deg: 15}
    - {t: 18.6, at: [2.0, 2.4], yaw_deg: -60}       # train  3: living room, middle, facing E
    - {t: 24.6, at: [2.0, 2.4], yaw_deg: 60}
    - {t: 24.8, at: [5.8, 0.8], yaw_deg: 30}        # train  4: hallway, south end, facing N
    - {t: 30.8, at: [5.8, 0.8], yaw_deg: 150}
    - {t: 31, at: [5.8, 7.2], yaw_deg: -150}        # train  5: hallway, north end, facing S
    - {t: 37, at: [5.8, 7.2], yaw_deg: -30}
    - {t: 37.2, at: [5.8, 5.3], yaw_deg: -60}       # train  6: hallway, facing E (D3)
    - {t: 43.2, at: [5.8, 5.3], yaw_deg: 60}
    - {t: 43.4, at: [5.8, 2.2], yaw_deg: 120}       # train  7: hallway, facing W (D1)
    - {t: 49.4, at: [5.8, 2.2], yaw_deg: -120}
    - {t: 49.6, at: [7.3, 3.8], yaw_deg: -15}       # train  8: kitchen, SW, facing NE
    - {t: 55.6, at: [7.3, 3.8], yaw_deg: 105}
    - {t: 55.8, at: [9.0, 4.4], yaw_deg: 75}        # train  9: kitchen, SE, facing NW
    - {t: 61.8, at: [9.0, 4.4], yaw_deg: -165}
    - {t: 62, at: [9.0, 7.0], yaw_deg: -75}         # train 10: kitchen, NE, facing SW
    - {t: 68, at: [9.0, 7.0], yaw_deg: -195}
    - {t: 68.2, at: [7.2, 7.0], yaw_deg: -105}      # train 11: kitchen, NW, facing SE
    - {t: 74.2, at: [7.2, 7.0], yaw_deg: 15}
    - {t: 74.4, at: [0.9, 5.1], yaw_deg: -15}       # train 12: dining room, SW, facing NE
    - {t: 80.4, at: [0.9, 5.1], yaw_deg: 105}
    - {t: 80.6, at: [4.0, 7.6], yaw_deg: -75}       # train 13: dining room, NE, facing SW
    - {t: 86.6, at: [4.0, 7.6], yaw_deg: -195}
    - {t: 86.8, at: [0.9, 7.6], yaw_deg: -105}      # train 14: dining room, NW, facing SE
    - {t: 92.8, at: [0.9, 7.6], yaw_deg: 15}
    - {t: 93, at: [3.4, 5.0], yaw_deg: 75}          # train 15: dining room, SE, facing NW
    - {t: 99, at: [3.4, 5.0], yaw_deg: 195}
    - {t: 99.2, at: [2.2, 3.9], yaw_deg: -150}      # held-out 16: living room, north, facing S
    - {t: 105.2, at: [2.2, 3.9], yaw_deg: -30}
    - {t: 105.4, at: [5.8, 3.8], yaw_deg: 120}      # held-out 17: hallway, facing W
    - {t: 111.4, at: [5.8, 3.8], yaw_deg: 240}
    - {t: 111.6, at: [8.6, 5.2], yaw_deg: 30}       # held-out 18: kitchen, middle, facing N
    - {t: 117.6, at: [8.6, 5.2], yaw_deg: 150}
    - {t: 117.8, at: [2.5, 7.6], yaw_deg: -150}     # held-out 19: dining room, north, facing S
    - {t: 123.8, at: [2.5, 7.6], yaw_deg: -30}
