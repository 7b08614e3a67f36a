# ../ratajczak2016/walk_close.yaml with people who never stop moving: an arm gesture or fidget starts
# about every 0.25 s, the head turns about once a second (docs/systems.md §1, "People who keep
# moving"). Run with: tests/systems/ratajczak2016_eval.py … --scene-dir this folder.
base: ../ratajczak2016/walk_close.yaml
people_idle: {gestures: 4, fidgets: 4, glances: 1, shifts: 0.5}
