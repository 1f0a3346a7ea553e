# One GoogleTest binary per library (label = library name), GUI tests under label `gui`,
# the layering check, and Google Benchmark binaries (built, never run by ctest).
find_package(GTest REQUIRED)
include(GoogleTest)

# reachlab_label_discovered_tests(<target> <labels> [<property> <value>...]): labels (a list)
# and further properties for the tests gtest_discover_tests finds in <target>. Not through its
# PROPERTIES: it flattens them, so LABELS "widgets;gui" became LABELS widgets plus a stray
# property named gui, and `ctest -L gui` ran none of the GUI QTests. A ctest include file run
# after the discovery's sets them on the discovered list (<target>_TESTS) instead.
function(reachlab_label_discovered_tests target labels)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake)
  set(extra "")
  foreach(arg ${ARGN})
    string(APPEND extra " \"${arg}\"")
  endforeach()
  file(WRITE ${file} "if(${target}_TESTS)\n  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${labels}\"${extra})\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${file})
endfunction()

# reachlab_add_test_suite(<name> LIBS <targets...> [MAIN <file>] [LABELS <labels...>])
# collects tests/<name>/*_test.cpp into reachlab_<name>_tests.
function(reachlab_add_test_suite name)
  cmake_parse_arguments(ARG "" "MAIN" "LIBS;LABELS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target reachlab_${name}_tests)
  add_executable(${target} ${sources} ${ARG_MAIN})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} reachlab_test_support GTest::gtest GTest::gmock)
  if(NOT ARG_MAIN)
    target_link_libraries(${target} PRIVATE GTest::gtest_main)
  endif()
  reachlab_target_defaults(${target})
  # A library's tests may reach its private headers (src/): the parts no other library uses.
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/${name}/src)
  target_compile_definitions(${target} PRIVATE
    REACHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    REACHLAB_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    REACHLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT ARG_LABELS)
    set(ARG_LABELS ${name})
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
  # A GUI main exits 77 when the build has GUI tests off: ctest shows them skipped.
  reachlab_label_discovered_tests(${target} "${ARG_LABELS}" SKIP_RETURN_CODE 77)
endfunction()

file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(reachlab_test_support STATIC ${support_sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_paths.h)
target_include_directories(reachlab_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reachlab_test_support PUBLIC reachlab::pipeline)
target_compile_definitions(reachlab_test_support PUBLIC
  REACHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  REACHLAB_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
reachlab_target_defaults(reachlab_test_support)

reachlab_add_test_suite(ik LIBS reachlab::ik)
reachlab_add_test_suite(pipeline LIBS reachlab::pipeline)
reachlab_add_test_suite(sessions LIBS reachlab::sessions)
reachlab_add_test_suite(widgets LIBS reachlab::widgets Qt5::Test ${VTK_LIBRARIES} MAIN ${CMAKE_CURRENT_SOURCE_DIR}/widgets/gui_main.cpp
                        LABELS "widgets;gui")
if(NOT REACHLAB_TESTS_GUI AND TARGET reachlab_widgets_tests)
  # Still registered, but disabled, so nothing silently vanishes from the list.
  target_compile_definitions(reachlab_widgets_tests PRIVATE REACHLAB_GUI_TESTS_DISABLED=1)
endif()

# The app tests run the real executables as a user would.
add_subdirectory(app)

add_test(NAME architecture.layering
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.cmake)
set_tests_properties(architecture.layering PROPERTIES LABELS architecture)

if(REACHLAB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# include/ is the API: a public header no other library uses belongs in its library's src/.
add_test(NAME architecture.public_headers_are_used
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/private_headers.py)
set_tests_properties(architecture.public_headers_are_used PROPERTIES LABELS architecture)
