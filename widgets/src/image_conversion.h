// Conversion of OpenCV images into VTK image data for display. OpenCV's row 0 is the top
// row, VTK's origin is bottom-left: the flip happens here, once, and nowhere else.
#pragma once

#include <vtkSmartPointer.h>
#include <opencv2/core.hpp>

class vtkImageData;

namespace reachlab::widgets {

// BGR or grey 8-bit image → RGB vtkImageData (3 components, unsigned char), flipped so that
// image row 0 appears at the top on screen. An empty image gives a 1×1 black image.
vtkSmartPointer<vtkImageData> toVtkImage(const cv::Mat& image);

// Writes into an existing vtkImageData, reallocating only when the size changes (per-frame use).
void copyToVtkImage(const cv::Mat& image, vtkImageData& target);

}  // namespace reachlab::widgets
