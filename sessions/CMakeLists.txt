# reachlab::sessions — HDF5 session format, writer thread, validated reader, reanalysis,
# reports and exports. HDF5 stays PRIVATE: public headers never include H5Cpp.h. No Qt/VTK.
reachlab_add_library(reachlab_sessions reachlab::sessions)
target_link_libraries(reachlab_sessions PUBLIC reachlab::pipeline
                                        PRIVATE ${HDF5_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(reachlab_sessions SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(reachlab_sessions PRIVATE ${HDF5_DEFINITIONS})
