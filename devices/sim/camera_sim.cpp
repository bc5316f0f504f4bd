#include "sim/camera_sim.h"

#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "decoders/qr_writer.h"

namespace waymark::sim {
namespace {

constexpr int kTexPxPerModule = 6;
constexpr int kSupersample = 3;
constexpr float kPaperWhite = 0.9f, kInk = 0.05f;
constexpr float kCeilingGray = 0.7f;
const cv::Vec3f kPink(0.78f, 0.38f, 0.95f);  // BGR reflectance of the pink border
const cv::Vec3f kWall(0.74f, 0.80f, 0.82f), kFloor(0.30f, 0.33f, 0.36f);

Eigen::Isometry3d robotToWorld(const Pose2& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(p.th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.x, p.y, 0);
  return t;
}

// The symbol as `waymark-cli landmarks` prints it: the largest modules for its size.
qr::BitMatrix encodeOrEmpty(const std::string& payload) {
  qr::BitMatrix m;
  if (!dev::writeQrLargestModules(payload, m)) return qr::BitMatrix(21);
  return m;
}

}  // namespace

CameraSim::CameraSim(const World& world, const CameraSpec& spec, Kind kind, uint64_t seed)
    : world_(world), spec_(spec), kind_(kind), exposure_ms_(spec.exposure_ms), rng_(seed) {
  buildTextures();
  buildBackground();
  const int w = spec_.info.width, h = spec_.info.height;
  // Vignetting: cos⁴-like fall-off to (1 − vignetting) at the corners.
  gain_.create(h, w, CV_32F);
  const double rmax = std::hypot(w / 2.0, h / 2.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r = std::hypot(x - w / 2.0, y - h / 2.0) / rmax;
      gain_.at<float>(y, x) = static_cast<float>(1.0 - spec_.vignetting * r * r);
    }
  if (kind_ == Kind::kFront) cv::cvtColor(gain_, gain_, cv::COLOR_GRAY2BGR);
  noise_.create(h + 64, w + 64, kind_ == Kind::kFront ? CV_32FC3 : CV_32F);
  rng_.fill(noise_, cv::RNG::NORMAL, 0, spec_.noise_sigma / 255.0);  // in reflectance units at 1 ms
  bool distorted = false;
  for (double d : spec_.info.dist) distorted = distorted || d != 0;
  if (distorted) {
    map_x_.create(h, w, CV_32F);
    map_y_.create(h, w, CV_32F);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const cv::Point2d n =
            spec_.info.undistort({static_cast<double>(x), static_cast<double>(y)});
        map_x_.at<float>(y, x) = static_cast<float>(spec_.info.fx * n.x + spec_.info.cx);
        map_y_.at<float>(y, x) = static_cast<float>(spec_.info.fy * n.y + spec_.info.cy);
      }
    // Fixed-point maps: remap runs about twice as fast with them.
    cv::convertMaps(map_x_, map_y_, map_fixed_, map_frac_, CV_16SC2);
  }
}

void CameraSim::buildTextures() {
  textures_.clear();
  if (kind_ == Kind::kCeiling) {
    for (const CeilingLandmark& l : world_.landmarks) {
      const qr::BitMatrix m = encodeOrEmpty(l.payload);
      const int side_mod = m.dim() + 8;
      Texture t;
      t.img = cv::Mat(side_mod * kTexPxPerModule, side_mod * kTexPxPerModule, CV_32F,
                      cv::Scalar(kPaperWhite));
      for (int y = 0; y < m.dim(); ++y)
        for (int x = 0; x < m.dim(); ++x)
          if (m.get(x, y))
            t.img(cv::Rect((x + 4) * kTexPxPerModule, (y + 4) * kTexPxPerModule, kTexPxPerModule,
                           kTexPxPerModule))
                .setTo(kInk);
      t.mask = cv::Mat(t.img.size(), CV_32F, cv::Scalar(1));
      const double mod_m = l.size_m / m.dim(), yaw = l.yaw_deg * M_PI / 180;
      const cv::Point3d e1(std::cos(yaw), std::sin(yaw), 0), e2(-std::sin(yaw), std::cos(yaw), 0);
      const cv::Point3d c(l.x, l.y, world_.ceiling_height_m);
      t.e1 = e1 * (mod_m / kTexPxPerModule);
      t.e2 = e2 * (mod_m / kTexPxPerModule);
      t.origin = c - (e1 + e2) * (side_mod / 2.0 * mod_m);
      textures_.push_back(std::move(t));
    }
    return;
  }
  for (const WallTarget& wt : world_.targets) {
    const qr::BitMatrix m = encodeOrEmpty(wt.payload);
    const double mod_m = wt.size_m / m.dim();
    const int border_px = static_cast<int>(std::lround(wt.border_m / mod_m * kTexPxPerModule));
    const int code_px = (m.dim() + 8) * kTexPxPerModule;
    const int side = code_px + 2 * border_px;
    Texture t;
    t.img = cv::Mat(side, side, CV_32FC3, cv::Scalar(kPink[0], kPink[1], kPink[2]));
    t.img(cv::Rect(border_px, border_px, code_px, code_px))
        .setTo(cv::Scalar(kPaperWhite, kPaperWhite, kPaperWhite));
    for (int y = 0; y < m.dim(); ++y)
      for (int x = 0; x < m.dim(); ++x)
        if (m.get(x, y))
          t.img(cv::Rect(border_px + (x + 4) * kTexPxPerModule,
                         border_px + (y + 4) * kTexPxPerModule, kTexPxPerModule, kTexPxPerModule))
              .setTo(cv::Scalar(kInk, kInk, kInk));
    t.mask = cv::Mat(t.img.size(), CV_32F, cv::Scalar(1));
    const double yaw = wt.yaw_deg * M_PI / 180;
    // Seen from the front (looking along −normal), image right is e1 and down is −z.
    const cv::Point3d e1(-std::sin(yaw), std::cos(yaw), 0), e2(0, 0, -1);
    const double px_m = mod_m / kTexPxPerModule;
    t.e1 = e1 * px_m;
    t.e2 = e2 * px_m;
    t.origin = cv::Point3d(wt.x, wt.y, wt.z) - (e1 + e2) * (side / 2.0 * px_m);
    textures_.push_back(std::move(t));
  }
}

void CameraSim::buildBackground() {
  const loc::CameraInfo& ci = spec_.info;
  if (kind_ == Kind::kCeiling) {
    background_ = cv::Mat(ci.height, ci.width, CV_32F, cv::Scalar(kCeilingGray));
    return;
  }
  // Wall above the horizon, floor below: a pixel sees the floor when its ray points down. The
  // robot stays level, so this depends on the mount only.
  background_.create(ci.height, ci.width, CV_32FC3);
  const Eigen::Matrix3d r = spec_.mount.transform().linear();
  for (int y = 0; y < ci.height; ++y) {
    const Eigen::Vector3d ray = r * Eigen::Vector3d(0, (y - ci.cy) / ci.fy, 1);
    background_.row(y).setTo(ray.z() < 0 ? cv::Scalar(kFloor[0], kFloor[1], kFloor[2])
                                         : cv::Scalar(kWall[0], kWall[1], kWall[2]));
  }
}

void CameraSim::renderInto(cv::Mat& frame, const Pose2& pose) {
  const loc::CameraInfo& ci = spec_.info;
  const Eigen::Isometry3d t_wc = robotToWorld(pose) * spec_.mount.transform();
  const Eigen::Isometry3d t_cw = t_wc.inverse();
  const Eigen::Matrix3d K =
      (Eigen::Matrix3d() << ci.fx, 0, ci.cx, 0, ci.fy, ci.cy, 0, 0, 1).finished();
  background_.copyTo(frame);
  rois_.clear();
  for (const Texture& tex : textures_) {
    auto toCam = [&](const cv::Point3d& p) { return t_cw * Eigen::Vector3d(p.x, p.y, p.z); };
    const Eigen::Vector3d a1 = t_cw.linear() * Eigen::Vector3d(tex.e1.x, tex.e1.y, tex.e1.z);
    const Eigen::Vector3d a2 = t_cw.linear() * Eigen::Vector3d(tex.e2.x, tex.e2.y, tex.e2.z);
    const Eigen::Vector3d o = toCam(tex.origin) + 0.5 * (a1 + a2);  // texture pixel (0,0) centre
    // Corners must all lie in front of the camera.
    const double W = tex.img.cols, Hh = tex.img.rows;
    double minx = 1e9, miny = 1e9, maxx = -1e9, maxy = -1e9;
    bool behind = false;
    for (auto [u, v] :
         {std::pair{-0.5, -0.5}, {W - 0.5, -0.5}, {W - 0.5, Hh - 0.5}, {-0.5, Hh - 0.5}}) {
      const Eigen::Vector3d p = o + u * a1 + v * a2;
      if (p.z() < 0.05) {
        behind = true;
        break;
      }
      const Eigen::Vector3d q = K * p;
      minx = std::min(minx, q.x() / q.z());
      maxx = std::max(maxx, q.x() / q.z());
      miny = std::min(miny, q.y() / q.z());
      maxy = std::max(maxy, q.y() / q.z());
    }
    if (behind) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(minx)) - 1);
    const int y0 = std::max(0, static_cast<int>(std::floor(miny)) - 1);
    const int x1 = std::min(ci.width, static_cast<int>(std::ceil(maxx)) + 2);
    const int y1 = std::min(ci.height, static_cast<int>(std::ceil(maxy)) + 2);
    if (x1 <= x0 || y1 <= y0) continue;
    // Texture pixel → supersampled ROI pixel: S · K · [a1 a2 o].
    Eigen::Matrix3d M;
    M.col(0) = a1;
    M.col(1) = a2;
    M.col(2) = o;
    // Supersampling anti-aliases a minified texture; a magnified one (a code seen up close)
    // needs none: enough samples per pixel to cover every texel, at most kSupersample.
    const Eigen::Vector3d mid = o + 0.5 * W * a1 + 0.5 * Hh * a2;
    const double px_per_texel = ci.fx * std::max(a1.norm(), a2.norm()) / std::max(0.05, mid.z());
    const double F =
        std::clamp(std::ceil(1.0 / std::max(1e-6, px_per_texel)), 1.0, double(kSupersample));
    Eigen::Matrix3d S;
    S << F, 0, (0.5 - x0) * F - 0.5, 0, F, (0.5 - y0) * F - 0.5, 0, 0, 1;
    const Eigen::Matrix3d H = S * K * M;
    cv::Matx33d h;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) h(r, c) = H(r, c);
    const cv::Size big((x1 - x0) * static_cast<int>(F), (y1 - y0) * static_cast<int>(F));
    cv::Mat warped, mask;
    cv::warpPerspective(tex.img, warped, h, big, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    cv::warpPerspective(tex.mask, mask, h, big, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    cv::Mat small, small_mask;
    cv::resize(warped, small, cv::Size(x1 - x0, y1 - y0), 0, 0, cv::INTER_AREA);
    cv::resize(mask, small_mask, cv::Size(x1 - x0, y1 - y0), 0, 0, cv::INTER_AREA);
    rois_.push_back(cv::Rect(x0, y0, x1 - x0, y1 - y0));
    cv::Mat roi = frame(rois_.back());
    // roi = roi·(1 − mask) + small (small is already premultiplied by the mask's coverage).
    cv::Mat inv = 1.0 - small_mask;
    if (roi.channels() == 3) cv::cvtColor(inv, inv, cv::COLOR_GRAY2BGR);
    cv::multiply(roi, inv, roi);
    roi += small;
  }
}

SimFrame CameraSim::render(const Pose2& pose, const Motion& motion, double stamp) {
  const loc::CameraInfo& ci = spec_.info;
  SimFrame f;
  f.stamp_s = stamp;
  f.true_pose = pose;
  f.exposure_ms = exposure_ms_;
  // Motion blur: sub-exposures spread over the exposure, as many as the blur is pixels long.
  const double exp_s = exposure_ms_ / 1000.0;
  const double depth = kind_ == Kind::kCeiling ? world_.ceiling_height_m - spec_.mount.z : 1.0;
  const double blur_px =
      exp_s * (std::abs(motion.v) * ci.fx / std::max(0.1, depth) + std::abs(motion.w) * ci.fx);
  const int n = std::clamp(static_cast<int>(std::ceil(blur_px)), 1, 6);
  if (n == 1) {
    renderInto(acc_, pose);
  } else {
    acc_ = cv::Mat::zeros(background_.size(), background_.type());
    for (int i = 0; i < n; ++i) {
      const double dt = exp_s * ((i + 0.5) / n - 0.5);
      Pose2 p = pose;
      p.th += motion.w * dt;
      p.x += motion.v * dt * std::cos(pose.th);
      p.y += motion.v * dt * std::sin(pose.th);
      renderInto(work_, p);
      cv::scaleAdd(work_, 1.0 / n, acc_, acc_);
    }
  }
  cv::Mat src = acc_;
  if (!map_x_.empty() && kind_ == Kind::kCeiling && n == 1) {
    // The ceiling is uniform: only the code regions change under the lens distortion, so only
    // their distorted bounding boxes are remapped.
    background_.copyTo(work_);
    for (const cv::Rect& r : rois_) {
      double minx = 1e9, miny = 1e9, maxx = -1e9, maxy = -1e9;
      for (int k = 0; k <= 8; ++k) {  // the box's outline, sampled, through the lens
        const double t = k / 8.0;
        for (const cv::Point2d u :
             {cv::Point2d(r.x + t * r.width, r.y), cv::Point2d(r.x + t * r.width, r.y + r.height),
              cv::Point2d(r.x, r.y + t * r.height),
              cv::Point2d(r.x + r.width, r.y + t * r.height)}) {
          cv::Point2d d;
          ci.project({(u.x - ci.cx) / ci.fx, (u.y - ci.cy) / ci.fy, 1.0}, d);
          minx = std::min(minx, d.x);
          miny = std::min(miny, d.y);
          maxx = std::max(maxx, d.x);
          maxy = std::max(maxy, d.y);
        }
      }
      const cv::Rect box =
          cv::Rect(cv::Point(static_cast<int>(minx) - 3, static_cast<int>(miny) - 3),
                   cv::Point(static_cast<int>(maxx) + 4, static_cast<int>(maxy) + 4)) &
          cv::Rect(0, 0, ci.width, ci.height);
      if (box.empty()) continue;
      cv::Mat out = work_(box);
      cv::remap(acc_, out, map_fixed_(box), map_frac_(box), cv::INTER_CUBIC, cv::BORDER_REPLICATE);
    }
    src = work_;
  } else if (!map_x_.empty()) {
    cv::remap(acc_, work_, map_fixed_, map_frac_, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
    src = work_;
  }
  // Light (exposure response: white paper ≈ 230 at 1 ms; vignetting) and sensor noise from a
  // pre-drawn field at a random offset, fused in one pass into the 8-bit frame.
  const int ox = static_cast<int>(rng_.uniform(0, 64)), oy = static_cast<int>(rng_.uniform(0, 64));
  const float scale = static_cast<float>(255.0 * exposure_ms_ / 1.0);
  const int ch = src.channels(), cols = ci.width * ch;
  f.image.create(ci.height, ci.width, ch == 3 ? CV_8UC3 : CV_8UC1);
  for (int y = 0; y < ci.height; ++y) {
    const float* __restrict a = src.ptr<float>(y);
    const float* __restrict g = gain_.ptr<float>(y);
    const float* __restrict nz = noise_.ptr<float>(y + oy) + ox * ch;
    uint8_t* __restrict o = f.image.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      const float v = (a[x] * g[x] + nz[x]) * scale;
      o[x] = static_cast<uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
    }
  }
  ++frame_;
  return f;
}

}  // namespace waymark::sim
