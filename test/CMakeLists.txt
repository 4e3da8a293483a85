cmake_minimum_required(VERSION 3.10)
project(rescue_test)

find_package(catkin REQUIRED COMPONENTS rescue_sim rescue_slam rescue_mapping rescue_explore)
find_package(Eigen3 REQUIRED)
find_package(octomap REQUIRED)
catkin_package()

# Experiments across packages (simulator + estimators, ROS-free cores): bench/rfid_slam_sweep runs this.
add_executable(rfid_slam_sweep src/rfid_slam_sweep.cpp)
target_include_directories(rfid_slam_sweep PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(rfid_slam_sweep ${catkin_LIBRARIES} Eigen3::Eigen)
# Every pose tracker on every shipped scenario against ground truth (bench/scenario_sweep).
add_executable(scenario_sweep src/scenario_sweep.cpp)
target_include_directories(scenario_sweep PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(scenario_sweep ${catkin_LIBRARIES} Eigen3::Eigen)
add_executable(drfid_orders src/drfid_orders.cpp)
target_include_directories(drfid_orders PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(drfid_orders ${catkin_LIBRARIES} Eigen3::Eigen)
# Elevation mapping against ground truth and OctoMap (bench/elevation_accuracy, bench/elevation_vs_octomap).
add_executable(elevation_bench src/elevation_bench.cpp)
target_include_directories(elevation_bench PRIVATE ${catkin_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(elevation_bench ${catkin_LIBRARIES} ${OCTOMAP_LIBRARIES} Eigen3::Eigen)
# The multi-robot planners on random and map-made tag graphs, with an optimal reference (bench/multirobot_planning).
# Headless multi-robot exploration with the shipped grid, explorer and planner cores (bench/exploration).
add_executable(exploration_bench src/exploration_bench.cpp)
target_include_directories(exploration_bench PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(exploration_bench ${catkin_LIBRARIES})
add_executable(multirobot_planning_bench src/multirobot_planning_bench.cpp)
target_include_directories(multirobot_planning_bench PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(multirobot_planning_bench ${catkin_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(rescue_slam REQUIRED)   # the nodelets under test must be built first
  find_package(rescue_sim REQUIRED)
  find_package(rescue_mapping REQUIRED)

  # 1. Nodelets under a manager, checked on their topics by a Python test node.
  add_rostest(tests/dead_reckoning_nodelet.test DEPENDENCIES rescue_slam_nodelets)
  add_rostest(tests/pdr_heading.test DEPENDENCIES rescue_slam_nodelets)
  add_rostest(tests/scan_matcher_nodelet.test DEPENDENCIES rescue_slam_nodelets)
  add_rostest(tests/drfid_sim.test DEPENDENCIES rescue_slam_nodelets rescue_sim_nodelets)
  add_rostest(tests/drfid_radio.test DEPENDENCIES rescue_slam_nodelets rescue_sim_nodelets)
  add_rostest(tests/explore_sim.test DEPENDENCIES rescue_slam_nodelets rescue_sim_nodelets rescue_explore_nodelets)
  add_rostest(tests/monitoring_agent.test DEPENDENCIES rescue_explore_nodelets)
  add_rostest(tests/drivers_emulated.test DEPENDENCIES rescue_slam_nodelets rescue_sim_nodelets rescue_drivers_nodelets)
  add_rostest(tests/global_grid_loops.test DEPENDENCIES rescue_mapping_nodelets)

  # 2. Bag replay: a bag generated at build time by a script of this package, played into a nodelet.
  set(DR_BAG ${PROJECT_BINARY_DIR}/dead_reckoning_circle.bag)
  add_custom_command(OUTPUT ${DR_BAG}
    COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/make_dead_reckoning_bag.py --output ${DR_BAG}
    DEPENDS ${PROJECT_SOURCE_DIR}/scripts/make_dead_reckoning_bag.py
    COMMENT "Generating the dead reckoning replay bag")
  add_custom_target(rescue_test_dead_reckoning_bag DEPENDS ${DR_BAG})
  add_rostest(tests/dead_reckoning_replay.test ARGS bag:=${DR_BAG}
    DEPENDENCIES rescue_test_dead_reckoning_bag rescue_slam_nodelets)

  # 3. A simulator run recorded at build time (deterministic) replayed into a robot's launch file.
  set(ZERG_BAG ${PROJECT_BINARY_DIR}/zerg_arena.bag)
  add_custom_command(OUTPUT ${ZERG_BAG}
    COMMAND record_scenario --scenario ${rescue_sim_SOURCE_PREFIX}/test/data/arena.yaml --output ${ZERG_BAG} --duration 20 --no-images
    DEPENDS record_scenario ${rescue_sim_SOURCE_PREFIX}/test/data/arena.yaml
    COMMENT "Recording the arena scenario for the Zerg replay test")
  add_custom_target(rescue_test_zerg_bag DEPENDS ${ZERG_BAG})
  add_rostest(tests/zerg_replay.test ARGS bag:=${ZERG_BAG} DEPENDENCIES rescue_test_zerg_bag rescue_slam_nodelets)
  add_rostest(tests/scan_matcher_replay.test ARGS bag:=${ZERG_BAG} DEPENDENCIES rescue_test_zerg_bag rescue_slam_nodelets)
  add_rostest(tests/replay_launch.test ARGS bag:=${ZERG_BAG} DEPENDENCIES rescue_test_zerg_bag rescue_slam_nodelets)
  add_rostest(tests/station_restart.test DEPENDENCIES rescue_slam_nodelets)
  add_rostest(tests/station_replay.test ARGS bag:=${ZERG_BAG} DEPENDENCIES rescue_test_zerg_bag rescue_slam_nodelets)
  add_rostest(tests/pedestrian_replay.test ARGS bag:=${ZERG_BAG} DEPENDENCIES rescue_test_zerg_bag rescue_slam_nodelets)

  # The Lurker's visual odometry: a run recorded with its side camera, replayed into lurker.launch.
  set(LURKER_BAG ${PROJECT_BINARY_DIR}/lurker_run.bag)
  add_custom_command(OUTPUT ${LURKER_BAG}
    COMMAND record_scenario --scenario ${rescue_sim_SOURCE_PREFIX}/test/data/lurker_run.yaml --output ${LURKER_BAG}
    DEPENDS record_scenario ${rescue_sim_SOURCE_PREFIX}/test/data/lurker_run.yaml
    COMMENT "Recording the Lurker run for the visual odometry replay test")
  add_custom_target(rescue_test_lurker_bag DEPENDS ${LURKER_BAG})
  add_rostest(tests/visual_odometry_replay.test ARGS bag:=${LURKER_BAG} DEPENDENCIES rescue_test_lurker_bag rescue_slam_nodelets)

  # A generic ROS robot (generic_robot.launch) on standard topics: the first 75 s of the real MIT CSAIL log
  # (data/generic_robot/ORIGIN.md) converted by rescue_launch's carmen_to_bag, with scripted tag reads.
  get_filename_component(TEST_DIR_REAL_ "${PROJECT_SOURCE_DIR}" REALPATH)
  get_filename_component(REPO_ROOT_ "${TEST_DIR_REAL_}" DIRECTORY)
  set(GENERIC_DATA ${PROJECT_SOURCE_DIR}/data/generic_robot)
  set(GENERIC_BAG ${PROJECT_BINARY_DIR}/generic_csail.bag)
  add_custom_command(OUTPUT ${GENERIC_BAG}
    COMMAND ${PYTHON_EXECUTABLE} ${REPO_ROOT_}/launch/scripts/carmen_to_bag --log ${GENERIC_DATA}/mit-csail-0-75s.clf.gz --tags ${GENERIC_DATA}/tags.yaml --out ${GENERIC_BAG}
    DEPENDS ${REPO_ROOT_}/launch/scripts/carmen_to_bag ${REPO_ROOT_}/launch/src/rescue_launch/carmen.py ${GENERIC_DATA}/mit-csail-0-75s.clf.gz ${GENERIC_DATA}/tags.yaml
    COMMENT "Converting the MIT CSAIL excerpt into a generic robot's bag")
  add_custom_target(rescue_test_generic_bag DEPENDS ${GENERIC_BAG})
  add_rostest(tests/generic_robot.test ARGS bag:=${GENERIC_BAG} DEPENDENCIES rescue_test_generic_bag rescue_slam_nodelets)

  # The mapping nodelets: a Lurker run over a ramp, without images, with truth odometry and tf.
  set(RAMP_BAG ${PROJECT_BINARY_DIR}/lurker_ramp.bag)
  add_custom_command(OUTPUT ${RAMP_BAG}
    COMMAND record_scenario --scenario ${rescue_sim_SOURCE_PREFIX}/test/data/lurker_ramp.yaml --output ${RAMP_BAG} --no-images --truth-tf
    DEPENDS record_scenario ${rescue_sim_SOURCE_PREFIX}/test/data/lurker_ramp.yaml
    COMMENT "Recording the Lurker ramp run for the elevation replay test")
  add_custom_target(rescue_test_ramp_bag DEPENDS ${RAMP_BAG})
  add_rostest(tests/elevation_replay.test ARGS bag:=${RAMP_BAG} DEPENDENCIES rescue_test_ramp_bag rescue_mapping_nodelets)

  # The bag generator itself: its ground truth must close the circle it claims.
  # The demo report's parts (scripts/rescue_report), with the venv's Python that has evo and simplekml.
  get_filename_component(TEST_DIR_REAL "${PROJECT_SOURCE_DIR}" REALPATH)  # catkin_ws/src/rescue_test -> test/
  get_filename_component(REPO_ROOT "${TEST_DIR_REAL}" DIRECTORY)
  catkin_run_tests_target("pytest" rescue_report "pytest-rescue_report.xml"
    COMMAND "env HOME=${CMAKE_CURRENT_BINARY_DIR} ${REPO_ROOT}/.venv/bin/python -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-rescue_report.xml ${REPO_ROOT}/scripts/tests/test_rescue_report.py")
  catkin_run_tests_target("pytest" bag_generator "pytest-bag_generator.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-bag_generator.xml ${PROJECT_SOURCE_DIR}/tests/test_bag_generator.py")
endif()
