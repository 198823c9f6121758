# A project that uses an installed spool exactly as a user's ECU or desk project would.
cmake_minimum_required(VERSION 3.25)
project(spool_consumer LANGUAGES CXX)

find_package(spool 0.1 CONFIG REQUIRED)

# two units that both call a design function template (docs/building.md, "Compile time")
add_executable(consumer main.cpp gain.cpp)
target_link_libraries(consumer PRIVATE spool::spool)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror)
