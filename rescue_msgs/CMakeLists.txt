cmake_minimum_required(VERSION 3.10)
project(rescue_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs nav_msgs sensor_msgs actionlib_msgs)

# Every .msg/.srv/.action in the folders is generated; adding a file needs no edit here.
file(GLOB MSG_FILES RELATIVE ${PROJECT_SOURCE_DIR}/msg ${PROJECT_SOURCE_DIR}/msg/*.msg)
file(GLOB SRV_FILES RELATIVE ${PROJECT_SOURCE_DIR}/srv ${PROJECT_SOURCE_DIR}/srv/*.srv)
file(GLOB ACTION_FILES RELATIVE ${PROJECT_SOURCE_DIR}/action ${PROJECT_SOURCE_DIR}/action/*.action)
file(GLOB MSG_FILES_ABS ${PROJECT_SOURCE_DIR}/msg/*.msg)
file(GLOB SRV_FILES_ABS ${PROJECT_SOURCE_DIR}/srv/*.srv)
add_message_files(FILES ${MSG_FILES})
add_service_files(FILES ${SRV_FILES})
add_action_files(FILES ${ACTION_FILES})
generate_messages(DEPENDENCIES std_msgs geometry_msgs nav_msgs sensor_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs nav_msgs sensor_msgs actionlib_msgs)

if(CATKIN_ENABLE_TESTING)
  # C++: one translation unit that includes every generated header and round-trips each type through serialisation.
  set(ALL_TYPES "")
  foreach(f ${MSG_FILES} ${SRV_FILES})
    get_filename_component(n ${f} NAME_WE)
    list(APPEND ALL_TYPES ${n})
  endforeach()
  foreach(f ${ACTION_FILES})
    get_filename_component(n ${f} NAME_WE)
    list(APPEND ALL_TYPES ${n}Action ${n}Goal ${n}Result ${n}Feedback)
  endforeach()
  set(INCLUDES "")
  set(CHECKS "")
  foreach(n ${ALL_TYPES})
    string(APPEND INCLUDES "#include <rescue_msgs/${n}.h>\n")
  endforeach()
  foreach(f ${MSG_FILES})
    get_filename_component(n ${f} NAME_WE)
    string(APPEND CHECKS "  EXPECT_TRUE(roundTrips<rescue_msgs::${n}>()) << \"${n}\";\n")
  endforeach()
  configure_file(test/all_messages.h.in ${PROJECT_BINARY_DIR}/test/all_messages.h @ONLY)
  # fill() for every type: each field a value of its own (genmsg reads the field lists, as the generators do).
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/test/filled_messages.h
    COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/make_filled_messages.py ${PROJECT_SOURCE_DIR}/msg
            ${PROJECT_SOURCE_DIR}/srv ${PROJECT_BINARY_DIR}/test/filled_messages.h
    DEPENDS ${PROJECT_SOURCE_DIR}/test/make_filled_messages.py ${MSG_FILES_ABS} ${SRV_FILES_ABS}
    COMMENT "Generating fill() for every rescue_msgs type")
  add_custom_target(rescue_msgs_filled_messages DEPENDS ${PROJECT_BINARY_DIR}/test/filled_messages.h)
  catkin_add_gtest(test_generated_cpp test/test_generated_cpp.cpp)
  add_dependencies(test_generated_cpp rescue_msgs_filled_messages)
  target_include_directories(test_generated_cpp PRIVATE ${PROJECT_BINARY_DIR}/test ${PROJECT_SOURCE_DIR}/test ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_generated_cpp ${catkin_LIBRARIES})
  add_dependencies(test_generated_cpp ${PROJECT_NAME}_generate_messages_cpp)

  catkin_run_tests_target("pytest" generated_python "pytest-generated_python.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-generated_python.xml ${PROJECT_SOURCE_DIR}/test/test_generated_python.py"
    DEPENDENCIES ${PROJECT_NAME}_generate_messages_py)
endif()
