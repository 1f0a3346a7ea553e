#include "reachlab/sessions/session_types.h"

#include <stdexcept>

namespace reachlab::sessions {

std::string imageStorageName(ImageStorage storage) {
  switch (storage) {
    case ImageStorage::None:
      return "none";
    case ImageStorage::Raw:
      return "raw";
    case ImageStorage::Jpeg:
      return "jpeg";
    case ImageStorage::Png:
      return "png";
  }
  return "none";
}

ImageStorage parseImageStorage(const std::string& name) {
  if (name == "none") return ImageStorage::None;
  if (name == "raw") return ImageStorage::Raw;
  if (name == "jpeg") return ImageStorage::Jpeg;
  if (name == "png") return ImageStorage::Png;
  throw std::invalid_argument("image storage '" + name + "' is not one of none, raw, jpeg, png");
}

}  // namespace reachlab::sessions
