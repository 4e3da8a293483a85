cmake_minimum_required(VERSION 3.10)
project(rescue_link)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/team_link scripts/broker DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The link's queues and the link itself against a real Mosquitto broker (ROS-free), the routing table, and two
  # bridges between two ROS masters (each test starts what it needs on free ports); a robot in its own network
  # namespace under link, bridge and broker faults (bench/radio_faults --quick; skipped, saying why, without root).
  catkin_run_tests_target("pytest" link "pytest-link.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-link.xml ${PROJECT_SOURCE_DIR}/test/test_link.py ${PROJECT_SOURCE_DIR}/test/test_routes.py ${PROJECT_SOURCE_DIR}/test/test_two_masters.py ${PROJECT_SOURCE_DIR}/test/test_netns.py")
endif()
