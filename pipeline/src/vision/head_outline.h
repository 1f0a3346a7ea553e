// The head from the silhouette's outline when its skin is not seen. Bowing toward the cameras
// (picking up a box, reaching low) turns the face to the floor: the cameras see hair, the skin
// blob the head is tracked by vanishes, and the prediction ran away (CMU 115_02: 400 mm off after
// ten frames, then lost for a second). The top of the head is still the top of the silhouette
// near where the head is predicted; the outline's top and width give the head's centre in each
// view, and the two views triangulate it.
#pragma once

#include <opencv2/core.hpp>

namespace reachlab::pipeline {
class ImageSegmenter;
}

namespace reachlab::pipeline::detail {

// In one view: the head's centre (pixels) from the silhouette of `view` (its last process()) in a
// window around `predicted_px` scaled by the head's radius in pixels. With the EmptyScene
// method the pixels the empty-scene test finds changed (also those the silhouette dropped as
// small parts: a crown cut off from the body by its hair) or shaded count as subject too (the
// hair of a bowed head in front of a surface of its colour but lighter reads as that surface in
// shadow; near the predicted head that is the head: its own shadow falls elsewhere, and any
// other shadow triangulates onto the wall or floor it lies on, outside the track's gate). The
// outline's top row is the first row from the window's top with at least a third of a radius of
// subject in the head's columns; the centre lies a radius below it, at the mean column of the
// subject in the 0.6 radius of rows under the top (the crown). False when the window holds no
// such row, or when the subject reaches the window's top edge (something is higher there: a
// raised arm, a box), or when the subject under the top spans the whole window in most rows
// (the back of a deep bow or the shoulders: wider than a head). No allocation.
bool headCentreFromOutline(const ImageSegmenter& view, cv::Point2d predicted_px, double radius_px,
                           cv::Point2d& centre_px);

}  // namespace reachlab::pipeline::detail
