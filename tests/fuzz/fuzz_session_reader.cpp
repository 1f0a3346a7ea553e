// libFuzzer target: SessionReader on arbitrary bytes (seeded with small real sessions). Every
// input must give a valid session or a FormatError/IoError — never a crash, leak or hang.
// Build and run: see docs/session-format.md ("Fuzzing the reader"). Not part of CTest.
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "reachlab/sessions/errors.h"
#include "reachlab/sessions/session_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/dev/shm/reachlab_fuzz_" + std::to_string(getpid()) + ".h5";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    reachlab::sessions::SessionReader reader(path);
    for (std::size_t i = 0; i < reader.frameCount() && i < 4; ++i) {
      cv::Mat left, right;
      try {
        reader.readImages(i, left, right);
      } catch (const reachlab::sessions::FormatError&) {
      }
    }
    for (const auto& name : reader.analysisNames()) {
      try {
        reader.readAnalysis(name);
      } catch (const reachlab::sessions::FormatError&) {
      }
    }
  } catch (const reachlab::sessions::FormatError&) {
  } catch (const reachlab::sessions::IoError&) {
  }
  return 0;
}
