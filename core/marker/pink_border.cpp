#include "marker/pink_border.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace waymark::marker {

const ParamGroup<MarkerParams>& markerParamGroup() {
  using P = MarkerParams;
  static const ParamGroup<P> g{
      "marker",
      "Pink border",
      {paramField(&P::method, {"method",
                               "Method",
                               "enum",
                               0,
                               1,
                               1,
                               "R+B vs G (the paper's combination) or an HSV window.",
                               {"R+B vs G", "HSV"}}),
       paramField(&P::min_score, {"min_score", "R+B vs G score", "", 0, 255, 1,
                                  "Pink when (R + B)/2 − G reaches this. Typical 45."}),
       paramField(&P::channel_margin, {"channel_margin", "Channel margin", "", 0, 255, 1,
                                       "R and B must each exceed G by this. Typical 40."}),
       paramField(&P::hue_min, {"hue_min", "Hue min", "", 0, 180, 1,
                                "HSV: lowest hue (OpenCV 0–180). Typical 140."}),
       paramField(&P::hue_max,
                  {"hue_max", "Hue max", "", 0, 180, 1, "HSV: highest hue. Typical 178."}),
       paramField(&P::sat_min, {"sat_min", "Saturation min", "", 0, 255, 1,
                                "HSV: minimum saturation. Typical 70."}),
       paramField(&P::val_min,
                  {"val_min", "Value min", "", 0, 255, 1, "HSV: minimum value. Typical 60."}),
       paramField(&P::open_px, {"open_px", "Opening", "px", 0, 15, 1,
                                "Opening kernel (removes specks). Typical 3."}),
       paramField(&P::close_px, {"close_px", "Closing", "px", 0, 25, 1,
                                 "Closing kernel (bridges gaps). Typical 5."}),
       paramField(&P::min_area_px, {"min_area_px", "Minimum area", "px", 0, 100000, 10,
                                    "Smaller components are not the border. Typical 120."}),
       paramField(&P::downscale,
                  {"downscale", "Downscale", "", 1, 8, 1, "Work image = input / this. Typical 2."}),
       paramField(&P::inner_margin,
                  {"inner_margin", "Inner margin", "", 0, 0.4, 0.01,
                   "Occluded frame: the box shrunk by this share per edge. Typical 0.12."})}};
  return g;
}

cv::Mat pinkMask(const cv::Mat& bgr, const MarkerParams& p) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  cv::Mat small;
  const int f = std::max(1, p.downscale);
  if (f > 1)
    cv::resize(bgr, small, cv::Size(bgr.cols / f, bgr.rows / f), 0, 0, cv::INTER_AREA);
  else
    small = bgr;
  cv::Mat mask(small.size(), CV_8U);
  if (p.method == MarkerMethod::kHsv) {
    cv::Mat hsv;
    cv::cvtColor(small, hsv, cv::COLOR_BGR2HSV);
    if (p.hue_min <= p.hue_max) {
      cv::inRange(hsv, cv::Scalar(p.hue_min, p.sat_min, p.val_min), cv::Scalar(p.hue_max, 255, 255),
                  mask);
    } else {  // a window across 0 (red side)
      cv::Mat a, b;
      cv::inRange(hsv, cv::Scalar(p.hue_min, p.sat_min, p.val_min), cv::Scalar(180, 255, 255), a);
      cv::inRange(hsv, cv::Scalar(0, p.sat_min, p.val_min), cv::Scalar(p.hue_max, 255, 255), b);
      mask = a | b;
    }
    return mask;
  }
  for (int y = 0; y < small.rows; ++y) {
    const cv::Vec3b* s = small.ptr<cv::Vec3b>(y);
    uint8_t* m = mask.ptr<uint8_t>(y);
    for (int x = 0; x < small.cols; ++x) {
      const int b = s[x][0], g = s[x][1], r = s[x][2];
      const bool pink =
          (r + b) / 2 - g >= p.min_score && r - g >= p.channel_margin && b - g >= p.channel_margin;
      m[x] = pink ? 255 : 0;
    }
  }
  return mask;
}

MarkerResult findPinkBorder(const cv::Mat& bgr, const MarkerParams& p) {
  MarkerResult out;
  cv::Mat mask = pinkMask(bgr, p);
  if (mask.empty()) return out;
  const int f = std::max(1, p.downscale);
  if (p.open_px > 1)
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_RECT, {p.open_px, p.open_px}));
  if (p.close_px > 1)
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_RECT, {p.close_px, p.close_px}));
  out.mask = mask;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const double scale2 = double(f) * f;
  int best = -1;
  for (int i = 1; i < n; ++i) {
    const double area = stats.at<int>(i, cv::CC_STAT_AREA) * scale2;
    if (area < p.min_area_px) continue;
    ++out.components;
    if (best < 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA))
      best = i;
  }
  if (best < 0) return out;
  out.found = true;
  out.area_px = stats.at<int>(best, cv::CC_STAT_AREA) * scale2;
  const cv::Rect sb(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
                    stats.at<int>(best, cv::CC_STAT_WIDTH),
                    stats.at<int>(best, cv::CC_STAT_HEIGHT));
  const cv::Rect full(0, 0, bgr.cols, bgr.rows);
  out.box = cv::Rect(sb.x * f, sb.y * f, sb.width * f, sb.height * f) & full;
  out.centroid = {(centroids.at<double>(best, 0) + 0.5) * f,
                  (centroids.at<double>(best, 1) + 0.5) * f};
  // The component's contours: the outer one, and its largest hole (the code's window).
  cv::Mat comp = labels(sb) == best;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(comp, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
  int outer = -1, hole = -1;
  double outer_area = 0, hole_area = 0;
  for (size_t i = 0; i < contours.size(); ++i) {
    const double a = cv::contourArea(contours[i]);
    if (hierarchy[i][3] < 0) {
      if (a > outer_area) {
        outer_area = a;
        outer = static_cast<int>(i);
      }
    } else if (a > hole_area) {
      hole_area = a;
      hole = static_cast<int>(i);
    }
  }
  if (outer >= 0)
    for (const auto& q : contours[outer])
      out.contour.push_back({(q.x + sb.x) * f + f / 2, (q.y + sb.y) * f + f / 2});
  // A hole counts when it is a real window (a tenth of the box at least), not a speck.
  if (hole >= 0 && hole_area >= 0.1 * sb.area()) {
    cv::Rect h = cv::boundingRect(contours[hole]);
    h = cv::Rect((h.x + sb.x) * f - f, (h.y + sb.y) * f - f, h.width * f + 2 * f,
                 h.height * f + 2 * f);
    out.inner = h & full;
    out.inner_from_hole = true;
  } else {
    const int mx = static_cast<int>(out.box.width * p.inner_margin),
              my = static_cast<int>(out.box.height * p.inner_margin);
    out.inner =
        cv::Rect(out.box.x + mx, out.box.y + my, out.box.width - 2 * mx, out.box.height - 2 * my) &
        full;
  }
  return out;
}

}  // namespace waymark::marker
