# A program outside robogan's tree that links the installed runtime (tools/package-test.sh
# configures it against `cmake --install` output and runs one design query):
#   cmake -S tests/consumer -B BUILD -DCMAKE_PREFIX_PATH=PREFIX && cmake --build BUILD
#   BUILD/robogan_consumer PREFIX/share/robogan/default.rgm 7 leg=2,wheel=4,legwheel=0
cmake_minimum_required(VERSION 3.25)
project(robogan_consumer LANGUAGES CXX)
find_package(robogan 0.1 REQUIRED)
add_executable(robogan_consumer main.cpp)
target_link_libraries(robogan_consumer PRIVATE robogan::runtime robogan::can)
target_compile_options(robogan_consumer PRIVATE -Wall -Wextra -Werror)
message(STATUS "robogan ${robogan_VERSION}: shipped model ${robogan_MODEL_FILE}")
