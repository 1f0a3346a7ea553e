#include "image_conversion.h"

#include <vtkImageData.h>

#include <cstring>
#include <opencv2/imgproc.hpp>

namespace reachlab::widgets {

void copyToVtkImage(const cv::Mat& image, vtkImageData& target) {
  const int width = image.empty() ? 1 : image.cols;
  const int height = image.empty() ? 1 : image.rows;
  int dims[3] = {0, 0, 0};
  target.GetDimensions(dims);
  if (dims[0] != width || dims[1] != height || target.GetNumberOfScalarComponents() != 3 ||
      target.GetScalarType() != VTK_UNSIGNED_CHAR) {
    target.SetDimensions(width, height, 1);
    target.AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  }
  auto* out = static_cast<unsigned char*>(target.GetScalarPointer());
  if (image.empty()) {
    std::memset(out, 0, 3);
    target.Modified();
    return;
  }
  CV_Assert(image.depth() == CV_8U && (image.channels() == 3 || image.channels() == 1));
  for (int row = 0; row < height; ++row) {
    // VTK row 0 is the bottom of the picture: image row `row` goes to VTK row height-1-row.
    unsigned char* dst = out + static_cast<std::size_t>(height - 1 - row) * width * 3;
    const unsigned char* src = image.ptr<unsigned char>(row);
    if (image.channels() == 3) {
      for (int col = 0; col < width; ++col) {
        dst[3 * col + 0] = src[3 * col + 2];
        dst[3 * col + 1] = src[3 * col + 1];
        dst[3 * col + 2] = src[3 * col + 0];
      }
    } else {
      for (int col = 0; col < width; ++col) dst[3 * col] = dst[3 * col + 1] = dst[3 * col + 2] = src[col];
    }
  }
  target.Modified();
}

vtkSmartPointer<vtkImageData> toVtkImage(const cv::Mat& image) {
  auto target = vtkSmartPointer<vtkImageData>::New();
  copyToVtkImage(image, *target);
  return target;
}

}  // namespace reachlab::widgets
