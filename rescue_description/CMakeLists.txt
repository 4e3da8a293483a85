cmake_minimum_required(VERSION 3.10)
project(rescue_description)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/robot_description DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY urdf launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The URDFs parse (urdfdom's check_urdf) and carry every frame the stack's nodes use; calibration files override
  # the mounts or fail with what is wrong.
  catkin_run_tests_target("pytest" description "pytest-description.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-description.xml ${PROJECT_SOURCE_DIR}/test/test_description.py")
endif()
