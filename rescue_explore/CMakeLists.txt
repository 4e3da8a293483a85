cmake_minimum_required(VERSION 3.10)
project(rescue_explore)
find_package(catkin REQUIRED)
catkin_package()
