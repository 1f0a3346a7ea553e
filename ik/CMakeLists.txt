# reachlab::ik — body models, FK, Jacobians, CoM, analytic IK, prioritized IK, collision
# geometry. Depends on Eigen (and FCL for collision queries) only: no OpenCV, Qt, VTK, HDF5.
reachlab_add_library(reachlab_ik reachlab::ik)
target_link_libraries(reachlab_ik PUBLIC Eigen3::Eigen PRIVATE fcl)
