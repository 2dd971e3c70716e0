# A project that uses an installed beamcontact through its CMake package
# (tests/package/check_installed_package.cmake builds and runs it).
cmake_minimum_required(VERSION 3.25)
project(beamcontact_consumer LANGUAGES CXX)
find_package(beamcontact 0.2 REQUIRED CONFIG)
add_executable(beamcontact_consumer main.cpp)
target_link_libraries(beamcontact_consumer PRIVATE beamcontact::harness)
target_compile_features(beamcontact_consumer PRIVATE cxx_std_20)
target_compile_definitions(beamcontact_consumer PRIVATE
  CONSUMER_SCENE="${beamcontact_DATA_DIR}/scenes/validation/cantilever_tip_load.toml")
