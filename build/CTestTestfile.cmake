# CMake generated Testfile for 
# Source directory: /work/main
# Build directory: /work/main/build
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
include("/work/main/build/radiant_tests[1]_include.cmake")
add_test([=[slow_statistics]=] "/work/main/build/radiant_tests" "--gtest_filter=*Slow*")
set_tests_properties([=[slow_statistics]=] PROPERTIES  LABELS "slow" _BACKTRACE_TRIPLES "/work/main/CMakeLists.txt;64;add_test;/work/main/CMakeLists.txt;0;")
