# Fails when a library includes headers of a layer it must not see (ARCHITECTURE.md):
# ik: no OpenCV, Qt, VTK, HDF5; pipeline: no Qt, VTK, HDF5; sessions: no Qt, VTK; widgets: no HDF5.
set(rules
  "ik|#include[ \t]*[<\"](opencv2/|Q[A-Z]|vtk|H5)"
  "pipeline|#include[ \t]*[<\"](Q[A-Z]|vtk|H5)"
  "sessions|#include[ \t]*[<\"](Q[A-Z]|vtk)"
  "widgets|#include[ \t]*[<\"](H5|hdf5)")
set(violations "")
foreach(rule IN LISTS rules)
  string(REPLACE "|" ";" parts "${rule}")
  list(GET parts 0 folder)
  list(SUBLIST parts 1 -1 pattern_parts)
  string(JOIN "|" pattern ${pattern_parts})
  file(GLOB_RECURSE files ${SOURCE_DIR}/${folder}/*.h ${SOURCE_DIR}/${folder}/*.hpp ${SOURCE_DIR}/${folder}/*.cpp)
  foreach(f IN LISTS files)
    file(STRINGS ${f} hits REGEX "${pattern}")
    foreach(hit IN LISTS hits)
      file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
      string(APPEND violations "  ${rel}: ${hit}\n")
    endforeach()
  endforeach()
endforeach()
if(violations)
  message(FATAL_ERROR "layer rule broken (ik <- pipeline <- sessions <- widgets <- app):\n${violations}")
endif()
message(STATUS "layering: ok")
