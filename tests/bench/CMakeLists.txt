# Google Benchmark binaries: one per tests/bench/bench_*.cpp, named reachlab_bench_<name>.
# Built with the project, never run by ctest (speed is not a unit test).
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source IN LISTS bench_sources)
  get_filename_component(stem ${source} NAME_WE)
  string(REPLACE "bench_" "" name ${stem})
  add_executable(reachlab_bench_${name} ${source})
  target_link_libraries(reachlab_bench_${name} PRIVATE reachlab::sessions reachlab_test_support benchmark::benchmark_main)
  reachlab_target_defaults(reachlab_bench_${name})
endforeach()
# bench_collision compares our closed-form capsule–box distance with FCL's.
if(TARGET reachlab_bench_collision)
  target_link_libraries(reachlab_bench_collision PRIVATE fcl)
endif()
