cmake_minimum_required(VERSION 3.10)
project(rescue_command)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/command_post scripts/rescue-wearable scripts/wearable_feed scripts/page_screenshot
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch protocol web DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The protocol, the store, the server and the wearable client, ROS-free (pytest over loopback HTTP).
  catkin_run_tests_target("pytest" protocol_and_server "pytest-protocol_and_server.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-protocol_and_server.xml ${PROJECT_SOURCE_DIR}/test/test_protocol.py ${PROJECT_SOURCE_DIR}/test/test_server.py ${PROJECT_SOURCE_DIR}/test/test_export.py")
  find_package(rostest REQUIRED)
  add_rostest(test/command_post.test)
  add_rostest(test/status_page.test)
endif()
