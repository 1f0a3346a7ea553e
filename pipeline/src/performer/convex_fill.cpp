// The pixel rules follow OpenCV 4.6's drawing.cpp (FillConvexPoly with LINE_8, its Line2 and
// clipLine), which renders in 16.16 fixed point; matching them rule for rule is what keeps the
// synthetic images bit-identical to the ones cv::fillConvexPoly drew before.
// tests/pipeline/convex_fill_test.cpp compares both on random polygons.
#include "performer/convex_fill.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace reachlab::pipeline {
namespace {

constexpr int kFixBits = 16;  // OpenCV's XY_SHIFT
constexpr std::int64_t kFixOne = std::int64_t{1} << kFixBits;
constexpr std::int64_t kFixHalf = kFixOne >> 1;

struct Pixel {  // the destination and what to write there
  uchar* data;
  std::size_t step;
  int width, height, bytes;
  uchar colour[4];

  void put(std::int64_t x, std::int64_t y) const {
    if (x < 0 || x >= width || y < 0 || y >= height) return;
    std::memcpy(data + static_cast<std::size_t>(y) * step + static_cast<std::size_t>(x) * bytes, colour,
                static_cast<std::size_t>(bytes));
  }
  void span(std::int64_t y, int x0, int x1) const {  // inclusive, already clipped to the row
    uchar* p = data + static_cast<std::size_t>(y) * step + static_cast<std::size_t>(x0) * bytes;
    if (bytes == 1) {
      std::memset(p, colour[0], static_cast<std::size_t>(x1 - x0 + 1));
      return;
    }
    // One pixel, then copies of what is already filled, doubling: a few long memcpy calls
    // instead of one short one per pixel.
    const std::size_t total = static_cast<std::size_t>(x1 - x0 + 1) * bytes;
    std::memcpy(p, colour, static_cast<std::size_t>(bytes));
    for (std::size_t done = bytes; done < total;) {
      const std::size_t n = std::min(done, total - done);
      std::memcpy(p + done, p, n);
      done += n;
    }
  }
};

// Cohen-Sutherland clip of a segment to [0, w-1] x [0, h-1] with OpenCV's arithmetic (a double
// quotient truncated to an integer), so a clipped outline steps through the same pixels.
// False when the segment lies wholly outside.
bool clipSegment(std::int64_t w, std::int64_t h, std::int64_t& x1, std::int64_t& y1, std::int64_t& x2,
                 std::int64_t& y2) {
  if (w <= 0 || h <= 0) return false;
  const std::int64_t right = w - 1, bottom = h - 1;
  auto code = [&](std::int64_t x, std::int64_t y) {
    return (x < 0) + (x > right) * 2 + (y < 0) * 4 + (y > bottom) * 8;
  };
  int c1 = code(x1, y1), c2 = code(x2, y2);
  if ((c1 & c2) == 0 && (c1 | c2) != 0) {
    if (c1 & 12) {  // the first end is above or below: move it onto that edge
      const std::int64_t a = c1 < 8 ? 0 : bottom;
      x1 += static_cast<std::int64_t>(static_cast<double>(a - y1) * (x2 - x1) / (y2 - y1));
      y1 = a;
      c1 = (x1 < 0) + (x1 > right) * 2;
    }
    if (c2 & 12) {
      const std::int64_t a = c2 < 8 ? 0 : bottom;
      x2 += static_cast<std::int64_t>(static_cast<double>(a - y2) * (x2 - x1) / (y2 - y1));
      y2 = a;
      c2 = (x2 < 0) + (x2 > right) * 2;
    }
    if ((c1 & c2) == 0 && (c1 | c2) != 0) {  // still left or right of the image
      if (c1) {
        const std::int64_t a = c1 == 1 ? 0 : right;
        y1 += static_cast<std::int64_t>(static_cast<double>(a - x1) * (y2 - y1) / (x2 - x1));
        x1 = a;
        c1 = 0;
      }
      if (c2) {
        const std::int64_t a = c2 == 1 ? 0 : right;
        y2 += static_cast<std::int64_t>(static_cast<double>(a - x2) * (y2 - y1) / (x2 - x1));
        x2 = a;
        c2 = 0;
      }
    }
  }
  return (c1 | c2) == 0;
}

// A line between two 16.16 fixed-point points: one pixel per step along the major axis, the
// minor coordinate advanced by a truncated fixed-point slope, plus the rounded end point.
void fixedPointLine(const Pixel& out, std::int64_t x1, std::int64_t y1, std::int64_t x2, std::int64_t y2) {
  if (!clipSegment(static_cast<std::int64_t>(out.width) << kFixBits,
                   static_cast<std::int64_t>(out.height) << kFixBits, x1, y1, x2, y2))
    return;
  const std::int64_t dx = x2 - x1, dy = y2 - y1;
  const std::int64_t ax = dx < 0 ? -dx : dx, ay = dy < 0 ? -dy : dy;
  const bool along_x = ax > ay;
  // Walk in increasing major coordinate: swap the ends when the segment runs backwards.
  if ((along_x && dx < 0) || (!along_x && dy < 0)) {
    std::swap(x1, x2);
    std::swap(y1, y2);
  }
  out.put((x2 + kFixHalf) >> kFixBits, (y2 + kFixHalf) >> kFixBits);
  if (along_x) {
    const std::int64_t step = (y2 - y1) * kFixOne / (ax | 1);
    int count = static_cast<int>((x2 - x1) >> kFixBits);
    std::int64_t x = (x1 + kFixHalf) >> kFixBits, y = y1 + kFixHalf;
    for (; count >= 0; --count, ++x, y += step) out.put(x, y >> kFixBits);
  } else {
    const std::int64_t step = (x2 - x1) * kFixOne / (ay | 1);
    int count = static_cast<int>((y2 - y1) >> kFixBits);
    std::int64_t y = (y1 + kFixHalf) >> kFixBits, x = x1 + kFixHalf;
    for (; count >= 0; --count, ++y, x += step) out.put(x >> kFixBits, y);
  }
}

}  // namespace

void fillConvexPolygon(cv::Mat& image, const cv::Point* pts, int n, const cv::Scalar& colour, int shift) {
  if (image.depth() != CV_8U || image.channels() > 4)
    throw std::invalid_argument("fillConvexPolygon: the image must be 8-bit with 1 to 4 channels, not type " +
                                std::to_string(image.type()));
  if (shift < 1 || shift > kFixBits)
    throw std::invalid_argument("fillConvexPolygon: shift must be 1 to 16 fractional bits, not " +
                                std::to_string(shift));
  if (!pts || n <= 0 || image.empty()) return;
  Pixel out{image.data, image.step[0], image.cols, image.rows, static_cast<int>(image.elemSize()), {}};
  for (int c = 0; c < out.bytes; ++c) out.colour[c] = cv::saturate_cast<uchar>(colour[c]);

  const int up = kFixBits - shift;  // to 16.16
  const std::int64_t round = (std::int64_t{1} << shift) >> 1;
  // The outline, from the last vertex round to the first; and the bounds, lowest y first found.
  int top = 0;
  std::int64_t x_min = pts[0].x, x_max = pts[0].x, y_min = pts[0].y, y_max = pts[0].y;
  std::int64_t px = static_cast<std::int64_t>(pts[n - 1].x) << up;
  std::int64_t py = static_cast<std::int64_t>(pts[n - 1].y) << up;
  for (int i = 0; i < n; ++i) {
    if (pts[i].y < y_min) y_min = pts[i].y, top = i;
    y_max = std::max<std::int64_t>(y_max, pts[i].y);
    x_max = std::max<std::int64_t>(x_max, pts[i].x);
    x_min = std::min<std::int64_t>(x_min, pts[i].x);
    const std::int64_t qx = static_cast<std::int64_t>(pts[i].x) << up;
    const std::int64_t qy = static_cast<std::int64_t>(pts[i].y) << up;
    fixedPointLine(out, px, py, qx, qy);
    px = qx, py = qy;
  }
  x_min = (x_min + round) >> shift, x_max = (x_max + round) >> shift;
  y_min = (y_min + round) >> shift, y_max = (y_max + round) >> shift;
  if (n < 3 || x_max < 0 || y_max < 0 || x_min >= out.width || y_min >= out.height) return;
  y_max = std::min<std::int64_t>(y_max, out.height - 1);

  // Two chains of edges leave the top vertex, one each way round; each row is filled between
  // them. Edges shorter than a row are skipped; `budget` stops the walk after every edge.
  struct Chain {
    int vertex, direction;
    std::int64_t x, dx;
    std::int64_t row_end;  // the row where the current edge ends
  };
  Chain chain[2] = {{top, 1, -kFixOne, 0, y_min}, {top, n - 1, -kFixOne, 0, y_min}};
  int budget = n;
  for (std::int64_t y = y_min; y <= y_max; ++y) {
    for (Chain& c : chain) {
      if (y < c.row_end) continue;
      int from = c.vertex, to = (from + c.direction) % n;
      while (budget-- > 0) {
        const std::int64_t end = (pts[to].y + round) >> shift;
        if (end > y) {
          const std::int64_t xs = static_cast<std::int64_t>(pts[from].x) << up;
          const std::int64_t xe = static_cast<std::int64_t>(pts[to].x) << up;
          c.row_end = end;
          c.dx = ((xe - xs) * 2 + (end - y)) / (2 * (end - y));  // rounded slope
          c.x = xs;
          c.vertex = to;
          break;
        }
        from = to;
        to = (to + c.direction) % n;
      }
    }
    if (budget < 0) break;
    if (y >= 0) {
      const bool swapped = chain[0].x > chain[1].x;
      int x0 = static_cast<int>((chain[swapped ? 1 : 0].x + kFixHalf) >> kFixBits);
      int x1 = static_cast<int>((chain[swapped ? 0 : 1].x + kFixHalf) >> kFixBits);
      if (x1 >= 0 && x0 < out.width) out.span(y, std::max(x0, 0), std::min(x1, out.width - 1));
    }
    chain[0].x += chain[0].dx;
    chain[1].x += chain[1].dx;
  }
}

}  // namespace reachlab::pipeline
