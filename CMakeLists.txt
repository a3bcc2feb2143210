cmake_minimum_required(VERSION 3.20)
project(latdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LATDEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LATDEM_WERROR "Treat warnings as errors" ON)

set(LATDEM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(LATDEM_WERROR)
  list(APPEND LATDEM_WARNINGS -Werror)
endif()

find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

add_subdirectory(src/latdem)
add_subdirectory(src/latdem_fem)
add_subdirectory(src/latdem_io)
add_subdirectory(apps/latdem)

if(LATDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
