#include "reachlab/sessions/errors.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace reachlab::sessions {
namespace {

TEST(SessionFiles, RecognisesHdf5SignatureAndRejectsOthers) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string text = (dir / "reachlab_not_hdf5.txt").string();
  std::ofstream(text) << "this is not an HDF5 file\n";
  EXPECT_FALSE(isHdf5File(text));
  const std::string h5 = (dir / "reachlab_probe.h5").string();
  std::filesystem::remove(h5);
  // Made by a real third-party client, not by us.
  const std::string make = "/usr/bin/python3 -c \"import h5py; h5py.File('" + h5 + "', 'w').close()\"";
  ASSERT_EQ(std::system(make.c_str()), 0);
  EXPECT_TRUE(isHdf5File(h5));
}

TEST(SessionFiles, MissingFileIsAnIoErrorNamingThePath) {
  try {
    isHdf5File("/nonexistent/session.h5");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/session.h5"), std::string::npos);
  }
}

}  // namespace
}  // namespace reachlab::sessions
