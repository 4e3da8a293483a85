cmake_minimum_required(VERSION 3.10)
project(rescue_victim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib rescue_msgs rescue_common sensor_msgs nav_msgs
  geometry_msgs visualization_msgs cv_bridge tf2 tf2_ros tf2_eigen diagnostic_updater)
find_package(Eigen3 REQUIRED)
find_package(Boost REQUIRED)  # Boost.Graph's Boykov-Kolmogorov max-flow (header only)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs objdetect ml)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)  # the registry's store
# GLPK (Debian libglpk-dev) ships no CMake config.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES rescue_victim_core rescue_victim_node_options
  CATKIN_DEPENDS rescue_msgs rescue_common
  DEPENDS EIGEN3)

# ROS-free core: OpenCV, Eigen, GLPK, Boost.Graph, yaml-cpp. Nothing in src/ outside src/nodelets includes a ROS header.
add_library(rescue_victim_core src/evidence.cpp src/mrf.cpp src/learning.cpp src/registry.cpp)
target_include_directories(rescue_victim_core PUBLIC include ${Boost_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${GLPK_INCLUDE_DIR})
target_link_libraries(rescue_victim_core PUBLIC Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp ${GLPK_LIBRARY} SQLite::SQLite3)
target_compile_options(rescue_victim_core PRIVATE -fPIC)

# The nodelets' options and their parameter sets (rescue_common_core: ROS-free too).
add_library(rescue_victim_node_options src/node_options.cpp)
target_include_directories(rescue_victim_node_options PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(rescue_victim_node_options PUBLIC rescue_victim_core ${catkin_LIBRARIES})
target_compile_options(rescue_victim_node_options PRIVATE -fPIC)

# Nodelets: thin glue between messages, parameters and the core.
add_library(rescue_victim_nodelets src/nodelets/evidence_extractor_nodelet.cpp src/nodelets/victim_detector_nodelet.cpp
  src/nodelets/victim_registry_nodelet.cpp)
target_include_directories(rescue_victim_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(rescue_victim_nodelets rescue_victim_node_options ${catkin_LIBRARIES})
add_dependencies(rescue_victim_nodelets ${catkin_EXPORTED_TARGETS})

# Offline tools (SPEC.md 6.5): weights by max-margin learning, edge types by the genetic model selection, and the
# benches' evaluation of MRF, SVM and HOG on a labelled data set.
foreach(tool mrf_train mrf_model_select victim_eval)
  add_executable(${tool} src/tools/${tool}.cpp)
  target_link_libraries(${tool} rescue_victim_core)
endforeach()

install(TARGETS rescue_victim_core rescue_victim_node_options rescue_victim_nodelets mrf_train mrf_model_select victim_eval
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS test/victim_sim_test.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_victim_core test/gtest_main.cpp test/test_evidence.cpp test/test_mrf.cpp test/test_learning.cpp test/test_registry.cpp
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/test)
  target_link_libraries(test_victim_core rescue_victim_core)
  catkin_add_gtest(test_victim_node_options test/gtest_main.cpp test/test_node_options.cpp)
  target_link_libraries(test_victim_node_options rescue_victim_node_options)
  target_compile_definitions(test_victim_node_options PRIVATE RESCUE_VICTIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  target_compile_definitions(test_victim_core PRIVATE RESCUE_VICTIM_DIR="${PROJECT_SOURCE_DIR}"
    FACE_CASCADE="/usr/share/opencv4/haarcascades/haarcascade_frontalface_alt2.xml")
  # Detection on simulator-rendered scenes, MRF against the SVM on held-out folds.
  catkin_run_tests_target("pytest" rendered_scenes "pytest-rendered_scenes.xml"
    COMMAND "env VICTIM_DATASET=${CATKIN_DEVEL_PREFIX}/lib/rescue_sim/victim_dataset VICTIM_EVAL=$<TARGET_FILE:victim_eval> VICTIM_MODEL=${PROJECT_SOURCE_DIR}/config/victim_model.yaml ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-rendered_scenes.xml ${PROJECT_SOURCE_DIR}/test/test_rendered_scenes.py"
    DEPENDENCIES victim_eval victim_dataset)
  find_package(rostest REQUIRED)
  add_rostest(test/victim_sim.test DEPENDENCIES rescue_victim_nodelets rescue_sim_nodelets)
endif()
