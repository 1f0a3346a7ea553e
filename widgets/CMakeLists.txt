# reachlab::widgets — Qt/VTK views: stereo image views with overlays, 3D scene, charts,
# panels. VTK is PRIVATE (no public header includes it: a user of the widgets needs Qt only);
# no HDF5. Threads: the reanalysis panel runs its job on a QThread of its own (the session's HDF5
# is then touched by that thread only, the player's reader released first).
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTOUIC ON)
set(CMAKE_AUTORCC ON)
file(GLOB_RECURSE widget_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h)
reachlab_add_library(reachlab_widgets reachlab::widgets ${widget_headers})
target_link_libraries(reachlab_widgets PUBLIC reachlab::sessions Qt5::Widgets PRIVATE ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS reachlab_widgets MODULES ${VTK_LIBRARIES})
