# reachlab::pipeline — frame sources (incl. the synthetic performer), calibration, vision,
# tracking and the per-frame Runner. Depends on ik, OpenCV, Eigen, Threads: no Qt/VTK/HDF5.
reachlab_add_library(reachlab_pipeline reachlab::pipeline)
target_link_libraries(reachlab_pipeline PUBLIC reachlab::ik ${OpenCV_LIBS} Threads::Threads
                                        PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(reachlab_pipeline SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
