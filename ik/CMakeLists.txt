# reachlab::ik — body models, FK, Jacobians, CoM, analytic IK, prioritized IK, collision
# geometry. Depends on Eigen (and FCL for collision queries) only: no OpenCV, Qt, VTK, HDF5.
reachlab_add_library(reachlab_ik reachlab::ik)
target_link_libraries(reachlab_ik PUBLIC Eigen3::Eigen PRIVATE fcl)
# Numeric code throughout: sqrt need not set errno and selects may be if-converted (no FP trap
# semantics); neither changes any computed value. The analytic swivel search's candidate loop
# only vectorises with them, and the PIK's normalisations and Cholesky keep sqrt inline.
target_compile_options(reachlab_ik PRIVATE -fno-math-errno -fno-trapping-math)
