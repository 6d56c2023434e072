# A project of its own that uses an installed jointblocks: scripts/test-install.sh installs the
# package into a prefix and builds this against it (CMAKE_PREFIX_PATH=<prefix>).
cmake_minimum_required(VERSION 3.25)
project(jointblocks_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(jointblocks 0.1 REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE jointblocks::runtime jointblocks::robot
  jointblocks::joint_blocks)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
