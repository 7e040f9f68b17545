# A project outside smash that finds the installed package and links smash::smash.
cmake_minimum_required(VERSION 3.25)
project(smash_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(EXPECTED_VERSION "" CACHE STRING "The version the installed package must have")
find_package(smash ${EXPECTED_VERSION} EXACT CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE smash::smash)
target_compile_definitions(consumer PRIVATE EXPECTED_VERSION="${EXPECTED_VERSION}")
