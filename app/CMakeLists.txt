# app — wiring only: the workstation `reachlab` and the headless `reachlab-cli`.
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

# Each CLI command lives in its own cli/*.cpp and registers itself (see cli/command.h),
# so adding a command never edits a shared list.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(reachlab-cli cli_main.cpp ${cli_sources})
target_include_directories(reachlab-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reachlab-cli PRIVATE reachlab::sessions CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(reachlab-cli PRIVATE REACHLAB_VERSION="${PROJECT_VERSION}")
reachlab_target_defaults(reachlab-cli)

# The workstation's wiring (main window, controller, factory) as a library, so the GUI tests
# drive the same MainWindow the executable shows.
file(GLOB gui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.h)
add_library(reachlab_app_gui STATIC ${gui_sources})
target_include_directories(reachlab_app_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reachlab_app_gui PUBLIC reachlab::widgets reachlab::sessions ${VTK_LIBRARIES} PRIVATE CLI11::CLI11)
target_compile_definitions(reachlab_app_gui PRIVATE REACHLAB_VERSION="${PROJECT_VERSION}")
reachlab_target_defaults(reachlab_app_gui)
vtk_module_autoinit(TARGETS reachlab_app_gui MODULES ${VTK_LIBRARIES})

add_executable(reachlab main.cpp)
target_link_libraries(reachlab PRIVATE reachlab_app_gui)
target_compile_definitions(reachlab PRIVATE REACHLAB_VERSION="${PROJECT_VERSION}")
reachlab_target_defaults(reachlab)
vtk_module_autoinit(TARGETS reachlab MODULES ${VTK_LIBRARIES})
