# A project that uses Hion the way a firmware team would: generate two controllers from one
# weights file at build time and link them. Built by tests/codegen/consumer_test.cmake, with
#   -DHION_CONSUMER_MODE=package       find_package(hion) from an installed prefix
#   -DHION_CONSUMER_MODE=subdirectory  add_subdirectory(<hion source> EXCLUDE_FROM_ALL)
#   -DHION_CONSUMER_MODE=plain         add_subdirectory(<hion source>), as a user would write it
# and -DWEIGHTS=<file.json>.
cmake_minimum_required(VERSION 3.25)
project(hion_consumer LANGUAGES CXX)

set(HION_CONSUMER_MODE "package" CACHE STRING "package or subdirectory")
if(HION_CONSUMER_MODE STREQUAL "package")
  find_package(hion 0.1 REQUIRED)
elseif(HION_CONSUMER_MODE STREQUAL "subdirectory")
  add_subdirectory(${HION_SOURCE_DIR} hion EXCLUDE_FROM_ALL)
elseif(HION_CONSUMER_MODE STREQUAL "plain")
  add_subdirectory(${HION_SOURCE_DIR} hion)
else()
  message(FATAL_ERROR "HION_CONSUMER_MODE must be package, subdirectory or plain")
endif()

hion_add_controller(plant_controller WEIGHTS ${WEIGHTS} SCALAR float NAMESPACE consumer::plant)
hion_add_controller(plant_planner WEIGHTS ${WEIGHTS} DERIVATIVES 3 COSTATE)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE plant_controller plant_planner)
