cmake_minimum_required(VERSION 3.10)
project(rescue_launch)
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()
catkin_install_python(PROGRAMS scripts/bringup_check scripts/carmen_to_bag DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  # Every launch file parses and names only packages and files that exist.
  foreach(f zerg.launch lurker.launch station.launch pedestrian.launch sim.launch record.launch demo.launch drivers.launch teleop.launch)
    roslaunch_add_file_check(${f})
  endforeach()
  roslaunch_add_file_check(generic_robot.launch odom_topic:=/odom)
  foreach(r zerg lurker responder)
    roslaunch_add_file_check(replay.launch bag:=/tmp/run.bag robot:=${r})
  endforeach()
  roslaunch_add_file_check(generic_robot.launch odom_topic:=/odom urdf:=${CMAKE_CURRENT_SOURCE_DIR}/../rescue_description/urdf/zerg.urdf bag:=/tmp/run.bag)
  # No robot or command-post node of any launch file reads the simulator's /sim/* topics.
  catkin_run_tests_target("pytest" no_sim_topics "pytest-no_sim_topics.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-no_sim_topics.xml ${PROJECT_SOURCE_DIR}/test/test_no_sim_topics.py")
  # The bring-up check's evaluation (missing, stale, slow, wrong type, unknown joints) on hand-made observations;
  # the CARMEN converter; a generic robot without odometry refused.
  catkin_run_tests_target("pytest" bringup "pytest-bringup.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-bringup.xml ${PROJECT_SOURCE_DIR}/test/test_bringup.py ${PROJECT_SOURCE_DIR}/test/test_generic_robot.py")
endif()
install(FILES zerg.launch lurker.launch station.launch pedestrian.launch sim.launch record.launch demo.launch drivers.launch teleop.launch generic_robot.launch replay.launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY rviz config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
