cmake_minimum_required(VERSION 3.10)
project(rescue_gui)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp rviz pluginlib rescue_msgs rescue_common rescue_drivers rescue_mapping sensor_msgs
  nav_msgs geometry_msgs tf2 tf2_ros tf2_geometry_msgs)
find_package(Qt5 REQUIRED COMPONENTS Widgets Test)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rescue_gui_core
  CATKIN_DEPENDS rescue_msgs)

# Qt-free, ROS-free core (Eigen): the team's state, the HUD's layers and geometry, driving, the e-stop, commands,
# victims, the map tools' arithmetic.
add_library(rescue_gui_core src/team.cpp src/hud.cpp src/operator.cpp src/victims.cpp src/map_tools.cpp)
target_include_directories(rescue_gui_core PUBLIC include)
target_link_libraries(rescue_gui_core PUBLIC Eigen3::Eigen)
target_compile_options(rescue_gui_core PRIVATE -fPIC)

# The rviz plugins: thin Qt widgets over the core (panels RoboGui and IncidentCommander, tool AssignTarget).
set(CMAKE_AUTOMOC ON)
add_library(rescue_gui_rviz src/rviz/operator_selection.cpp src/rviz/hud_view.cpp src/rviz/robo_gui_panel.cpp
  src/rviz/incident_commander_panel.cpp src/rviz/target_tool.cpp src/rviz/edit_map_tool.cpp src/rviz/align_map_tool.cpp
  src/rviz/operator_selection.h src/rviz/hud_view.h src/rviz/robo_gui_panel.h src/rviz/incident_commander_panel.h
  src/rviz/target_tool.h src/rviz/edit_map_tool.h src/rviz/align_map_tool.h)
target_include_directories(rescue_gui_rviz PUBLIC include src/rviz ${catkin_INCLUDE_DIRS})
target_link_libraries(rescue_gui_rviz rescue_gui_core Qt5::Widgets ${catkin_LIBRARIES})
add_dependencies(rescue_gui_rviz ${catkin_EXPORTED_TARGETS})
set(CMAKE_AUTOMOC OFF)

install(TARGETS rescue_gui_core rescue_gui_rviz
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(FILES plugin_description.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_gui_core test/gtest_main.cpp test/test_core.cpp)
  target_link_libraries(test_gui_core rescue_gui_core)
  # The panels and the tool in a real rviz under Xvfb (test/run_under_xvfb), driven with QTest.
  find_package(rostest REQUIRED)
  catkin_add_executable_with_gtest(test_gui_interaction test/test_gui_interaction.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(test_gui_interaction rescue_gui_rviz Qt5::Test Qt5::Widgets ${catkin_LIBRARIES})
  add_rostest(test/gui_interaction.test DEPENDENCIES test_gui_interaction)
endif()
