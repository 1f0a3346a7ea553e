#include "image_conversion.h"

#include <gtest/gtest.h>
#include <vtkImageData.h>

namespace reachlab::widgets {
namespace {

TEST(ImageConversion, FlipsRowsOnceAndSwapsBgrToRgb) {
  cv::Mat image(4, 3, CV_8UC3, cv::Scalar(0, 0, 0));
  image.at<cv::Vec3b>(0, 1) = cv::Vec3b(10, 20, 30);  // top row, BGR
  auto vtk_image = toVtkImage(image);
  int dims[3];
  vtk_image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 3);
  EXPECT_EQ(dims[1], 4);
  // Top row of the picture is VTK's last row (origin bottom-left).
  auto* px = static_cast<unsigned char*>(vtk_image->GetScalarPointer(1, 3, 0));
  EXPECT_EQ(px[0], 30);
  EXPECT_EQ(px[1], 20);
  EXPECT_EQ(px[2], 10);
  auto* bottom = static_cast<unsigned char*>(vtk_image->GetScalarPointer(1, 0, 0));
  EXPECT_EQ(bottom[0], 0);
}

TEST(ImageConversion, ReusesTheBufferWhenTheSizeIsUnchanged) {
  cv::Mat a(8, 8, CV_8UC1, cv::Scalar(5)), b(8, 8, CV_8UC1, cv::Scalar(9));
  auto target = toVtkImage(a);
  void* before = target->GetScalarPointer();
  copyToVtkImage(b, *target);
  EXPECT_EQ(before, target->GetScalarPointer());
  EXPECT_EQ(static_cast<unsigned char*>(target->GetScalarPointer())[0], 9);
}

}  // namespace
}  // namespace reachlab::widgets
