// Turning HDF5's error stack into one readable line, so IoError/FormatError messages carry
// the innermost cause (e.g. "No space left on device", "truncated file") and not just
// "H5Dwrite failed".
#pragma once

#include <H5Cpp.h>

#include <string>

namespace reachlab::sessions::detail {

// Silences HDF5's own stderr printing (once per process; cheap to call again).
void silenceHdf5();
// The current thread's HDF5 error stack, innermost first, joined by "; " (empty when none).
std::string hdf5ErrorStack();
// "<what>: <exception detail> (<stack>)".
std::string describe(const H5::Exception& e);

}  // namespace reachlab::sessions::detail
