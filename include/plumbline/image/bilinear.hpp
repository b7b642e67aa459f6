// Bilinear interpolation on a plain pixel grid: the one sampler of the core (shared/STYLE.md, turn
// 2 review). Pixel centres are at integers (the convention of camera.hpp); a position outside the
// grid is clamped to its border. It works on any buffer: the caller reads the pixels, so that
// OpenCV images, the texture atlas and grey float buffers share the arithmetic.
#pragma once

#include <algorithm>

namespace plumbline {

// The four pixels around a position and their weights, computed in T (float for 8-bit and float
// images, double for the atlas of the evaluation renderer).
template <class T>
struct BilinearTaps {
  double x = 0, y = 0;  // the position, clamped into [0, width - 1] x [0, height - 1]
  int x0 = 0, y0 = 0;   // top-left pixel
  int x1 = 0, y1 = 0;   // bottom-right pixel: x0 + 1, y0 + 1 unless the grid is one pixel wide
  T a = 0, b = 0;       // weights of column x1 and row y1

  // The interpolated value of the pixels at (x0, y0), (x1, y0), (x0, y1), (x1, y1).
  T Mix(T v00, T v10, T v01, T v11) const;
};

// The taps of (x, y) on a width x height grid.
template <class T>
BilinearTaps<T> ClampedBilinearTaps(double x, double y, int width, int height);

// The value at (x, y) of a one-channel width x height grid whose pixel (i, j) is at(i, j).
template <class T, class At>
T InterpolateBilinear(double x, double y, int width, int height, const At& at);

// Implementation

template <class T>
T BilinearTaps<T>::Mix(T v00, T v10, T v01, T v11) const {
  return (1 - b) * ((1 - a) * v00 + a * v10) + b * ((1 - a) * v01 + a * v11);
}

template <class T>
BilinearTaps<T> ClampedBilinearTaps(double x, double y, int width, int height) {
  BilinearTaps<T> t;
  t.x = std::min(std::max(x, 0.0), width - 1.0);
  t.y = std::min(std::max(y, 0.0), height - 1.0);
  // The last column (row) interpolates between the last two, with weight 1 on the last.
  t.x0 = std::min(static_cast<int>(t.x), width - 2 < 0 ? 0 : width - 2);
  t.y0 = std::min(static_cast<int>(t.y), height - 2 < 0 ? 0 : height - 2);
  t.x1 = std::min(t.x0 + 1, width - 1);
  t.y1 = std::min(t.y0 + 1, height - 1);
  t.a = static_cast<T>(t.x - t.x0);
  t.b = static_cast<T>(t.y - t.y0);
  return t;
}

template <class T, class At>
T InterpolateBilinear(double x, double y, int width, int height, const At& at) {
  const BilinearTaps<T> t = ClampedBilinearTaps<T>(x, y, width, height);
  return t.Mix(at(t.x0, t.y0), at(t.x1, t.y0), at(t.x0, t.y1), at(t.x1, t.y1));
}

}  // namespace plumbline
