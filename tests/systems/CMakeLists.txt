# System tests: the published models of configs/ run end to end, their outputs checked against
# the simulator's truth.

# System 1 (Ratajczak et al. 2016), configs/ratajczak2016.yaml, on three short windows of the
# simulated living room: outputs parse and lie in the image, presence follows the truth, the
# annotated video has every frame.
if(TARGET saccade AND TARGET saccade_drivers AND TARGET saccade_io)
  add_test(NAME ratajczak2016_run
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ratajczak2016_run_test.py
                   $<TARGET_FILE:saccade> ${CMAKE_SOURCE_DIR}/configs/ratajczak2016.yaml
                   ${CMAKE_SOURCE_DIR}/configs/scenes/living_room.yaml
                   ${CMAKE_CURRENT_BINARY_DIR}/ratajczak2016_run)
  set_tests_properties(ratajczak2016_run PROPERTIES TIMEOUT 600)
endif()
