cmake_minimum_required(VERSION 3.10)
project(rescue_test)

find_package(catkin REQUIRED)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(rescue_slam REQUIRED)   # the nodelets under test must be built first

  # 1. Nodelets under a manager, checked on their topics by a Python test node.
  add_rostest(tests/dead_reckoning_nodelet.test DEPENDENCIES rescue_slam_nodelets)

  # 2. Bag replay: a bag generated at build time by a script of this package, played into a nodelet.
  set(DR_BAG ${PROJECT_BINARY_DIR}/dead_reckoning_circle.bag)
  add_custom_command(OUTPUT ${DR_BAG}
    COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/make_dead_reckoning_bag.py --output ${DR_BAG}
    DEPENDS ${PROJECT_SOURCE_DIR}/scripts/make_dead_reckoning_bag.py
    COMMENT "Generating the dead reckoning replay bag")
  add_custom_target(rescue_test_dead_reckoning_bag DEPENDS ${DR_BAG})
  add_rostest(tests/dead_reckoning_replay.test ARGS bag:=${DR_BAG}
    DEPENDENCIES rescue_test_dead_reckoning_bag rescue_slam_nodelets)

  # The bag generator itself: its ground truth must close the circle it claims.
  catkin_run_tests_target("pytest" bag_generator "pytest-bag_generator.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-bag_generator.xml ${PROJECT_SOURCE_DIR}/tests/test_bag_generator.py")
endif()
