#include "vision/symbol_render.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace waymark::vision {

cv::Mat renderSymbol(const qr::BitMatrix& m, int module_px, int quiet, uint8_t dark,
                     uint8_t light) {
  const int side = (m.dim() + 2 * quiet) * module_px;
  cv::Mat img(side, side, CV_8UC1, cv::Scalar(light));
  for (int y = 0; y < m.dim(); ++y)
    for (int x = 0; x < m.dim(); ++x)
      if (m.get(x, y))
        img(cv::Rect((x + quiet) * module_px, (y + quiet) * module_px, module_px, module_px))
            .setTo(dark);
  return img;
}

cv::Mat distort(const cv::Mat& clean, const Distortion& d, int quiet_px, cv::Point2f* corners_out) {
  const double w = clean.cols, h = clean.rows;
  // Source corners of the image; project them through tilt (a rotation about an in-plane axis
  // seen by a pinhole at distance 2·size), then in-plane rotation and scale.
  const double f = 2.0 * std::max(w, h);
  const double ta = d.tilt_axis_deg * M_PI / 180, t = d.tilt_deg * M_PI / 180;
  const double ra = d.rotation_deg * M_PI / 180;
  auto project = [&](double x, double y) {
    double px = x - w / 2, py = y - h / 2;
    // Rotate into the tilt axis frame, tilt about the axis (x'), rotate back.
    const double ax = px * std::cos(-ta) - py * std::sin(-ta);
    const double ay = px * std::sin(-ta) + py * std::cos(-ta);
    const double y3 = ay * std::cos(t), z3 = ay * std::sin(t);
    const double s = f / (f + z3);
    const double bx = ax * s, by = y3 * s;
    px = bx * std::cos(ta) - by * std::sin(ta);
    py = bx * std::sin(ta) + by * std::cos(ta);
    const double rx = px * std::cos(ra) - py * std::sin(ra);
    const double ry = px * std::sin(ra) + py * std::cos(ra);
    return cv::Point2f(static_cast<float>(rx * d.scale), static_cast<float>(ry * d.scale));
  };
  const cv::Point2f src[4] = {{0, 0},
                              {static_cast<float>(w), 0},
                              {static_cast<float>(w), static_cast<float>(h)},
                              {0, static_cast<float>(h)}};
  cv::Point2f dst[4];
  float minx = 1e9f, miny = 1e9f, maxx = -1e9f, maxy = -1e9f;
  for (int i = 0; i < 4; ++i) {
    dst[i] = project(src[i].x, src[i].y);
    minx = std::min(minx, dst[i].x);
    maxx = std::max(maxx, dst[i].x);
    miny = std::min(miny, dst[i].y);
    maxy = std::max(maxy, dst[i].y);
  }
  const int canvas = d.canvas_px > 0
                         ? d.canvas_px
                         : static_cast<int>(std::ceil(std::max(maxx - minx, maxy - miny))) + 8;
  const cv::Point2f shift(canvas / 2.0f, canvas / 2.0f);
  for (auto& p : dst) p += shift;
  const cv::Mat H = cv::getPerspectiveTransform(src, dst);
  cv::Mat out;
  cv::warpPerspective(clean, out, H, cv::Size(canvas, canvas), cv::INTER_AREA, cv::BORDER_CONSTANT,
                      cv::Scalar(255));
  if (corners_out) {
    const float q = static_cast<float>(quiet_px);
    std::vector<cv::Point2f> c = {{q, q},
                                  {static_cast<float>(w) - q, q},
                                  {static_cast<float>(w) - q, static_cast<float>(h) - q},
                                  {q, static_cast<float>(h) - q}};
    std::vector<cv::Point2f> o;
    cv::perspectiveTransform(c, o, H);
    for (int i = 0; i < 4; ++i) corners_out[i] = o[i];
  }
  if (d.blur_sigma_px > 0) cv::GaussianBlur(out, out, cv::Size(0, 0), d.blur_sigma_px);
  if (d.light_gradient > 0 || d.noise_sigma > 0) {
    cv::Mat f32;
    out.convertTo(f32, CV_32F);
    if (d.light_gradient > 0)
      for (int y = 0; y < f32.rows; ++y) {
        float* r = f32.ptr<float>(y);
        for (int x = 0; x < f32.cols; ++x)
          r[x] *= static_cast<float>(1.0 - d.light_gradient * (x + y) / (2.0 * canvas));
      }
    if (d.noise_sigma > 0) {
      cv::Mat n(f32.size(), CV_32F);
      cv::RNG rng(d.seed);
      rng.fill(n, cv::RNG::NORMAL, 0, d.noise_sigma);
      f32 += n;
    }
    f32.convertTo(out, CV_8U);
  }
  return out;
}

}  // namespace waymark::vision
