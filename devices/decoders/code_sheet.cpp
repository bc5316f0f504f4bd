#include "decoders/code_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "decoders/qr_writer.h"

namespace waymark::dev {
namespace {

constexpr int kPageModulePx = 8;  // the page is drawn at this scale, then photographed smaller
constexpr int kQuietModules = 4;  // ISO/IEC 18004's quiet zone, between every two codes
const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-._~";

using Rng = std::mt19937_64;

double uniform(Rng& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

std::string randomText(Rng& rng, const std::string& prefix, size_t length) {
  std::string s = prefix;
  std::uniform_int_distribution<int> pick(0, static_cast<int>(sizeof(kAlphabet)) - 2);
  while (s.size() < length) s += kAlphabet[pick(rng)];
  return s;
}

// The longest text of the alphabet a symbol of `version` holds at `level` (byte mode), found
// once per version and level by bisection on the encoder itself.
size_t capacity(int version, qr::EcLevel level) {
  static std::map<std::pair<int, int>, size_t> cache;
  const auto key = std::make_pair(version, static_cast<int>(level));
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  size_t lo = 0, hi = 3000;
  while (lo < hi) {
    const size_t mid = (lo + hi + 1) / 2;
    QrWriteRequest req;
    req.data.assign(mid, 'a');
    req.version = version;
    req.level = level;
    req.mode = QrInputMode::kByte;
    qr::BitMatrix m;
    if (writeQr(req, m) && m.dim() == qr::dimensionForVersion(version))
      lo = mid;
    else
      hi = mid - 1;
  }
  return cache[key] = lo;
}

// A symbol of exactly `version` (a text longer than the version below holds), its text unique
// by its prefix.
Status encodeCode(Rng& rng, const std::string& prefix, int version, qr::EcLevel level,
                  SheetCode& code, qr::BitMatrix& m) {
  const size_t below = version > 1 ? capacity(version - 1, level) : prefix.size();
  const size_t top = capacity(version, level);
  if (top < prefix.size()) return {StatusCode::kInvalidArgument, "version too small for a text"};
  size_t length = static_cast<size_t>(
      uniform(rng, static_cast<double>(std::max(below + 1, prefix.size())), top + 0.999));
  for (; length >= prefix.size(); --length) {
    QrWriteRequest req;
    req.data = randomText(rng, prefix, length);
    req.version = version;
    req.level = level;
    req.mode = QrInputMode::kByte;
    if (writeQr(req, m) && m.dim() == qr::dimensionForVersion(version)) {
      code.text = req.data;
      code.version = version;
      return Status::ok();
    }
  }
  return {StatusCode::kInvalidArgument, "no text fits version " + std::to_string(version)};
}

// A quarter turn of the symbol (k × 90°): sheets print codes every way round.
qr::BitMatrix turned(const qr::BitMatrix& m, int k) {
  qr::BitMatrix r = m;
  for (int t = 0; t < k; ++t) {
    qr::BitMatrix n(r.dim());
    for (int y = 0; y < r.dim(); ++y)
      for (int x = 0; x < r.dim(); ++x) n.set(r.dim() - 1 - y, x, r.get(x, y));
    r = n;
  }
  return r;
}

// The flat page: codes in a grid of cells sized for the largest version, each at a random place
// in its cell and a random quarter turn. Corners in page px, in the symbol's own reading order.
Status drawPage(const SheetOptions& o, int index, Rng& rng, cv::Mat& page,
                std::vector<SheetCode>& codes) {
  const int cell = (qr::dimensionForVersion(o.version_max) + 2 * kQuietModules) * kPageModulePx;
  const int cols = std::min(o.codes, static_cast<int>(std::ceil(std::sqrt(o.codes * 4.0 / 3.0))));
  const int rows = (o.codes + cols - 1) / cols;
  const int margin = 2 * kQuietModules * kPageModulePx;
  page = cv::Mat(rows * cell + 2 * margin, cols * cell + 2 * margin, CV_8UC1, cv::Scalar(245));
  codes.clear();
  for (int k = 0; k < o.codes; ++k) {
    SheetCode code;
    qr::BitMatrix m;
    const int version = static_cast<int>(uniform(rng, o.version_min, o.version_max + 0.999));
    char prefix[32];
    std::snprintf(prefix, sizeof prefix, "P%dC%d.", index, k);
    const Status st = encodeCode(rng, prefix, version, o.level, code, m);
    if (!st) return st;
    const int quarter = static_cast<int>(uniform(rng, 0, 3.999));
    const qr::BitMatrix r = turned(m, quarter);
    const int side = r.dim() * kPageModulePx;
    const int slack = cell - side - 2 * kQuietModules * kPageModulePx;
    const int x0 = margin + (k % cols) * cell + kQuietModules * kPageModulePx +
                   static_cast<int>(uniform(rng, 0, slack + 0.999));
    const int y0 = margin + (k / cols) * cell + kQuietModules * kPageModulePx +
                   static_cast<int>(uniform(rng, 0, slack + 0.999));
    for (int y = 0; y < r.dim(); ++y)
      for (int x = 0; x < r.dim(); ++x)
        if (r.get(x, y))
          page(cv::Rect(x0 + x * kPageModulePx, y0 + y * kPageModulePx, kPageModulePx,
                        kPageModulePx))
              .setTo(20);
    // The drawn square's corners TL, TR, BR, BL, then rolled so that the first is the symbol's
    // own top-left after its quarter turns (each turn moves the symbol's TL one corner on).
    const float a = static_cast<float>(x0), b = static_cast<float>(y0);
    const float s = static_cast<float>(side);
    const std::array<cv::Point2f, 4> drawn = {cv::Point2f(a, b), cv::Point2f(a + s, b),
                                              cv::Point2f(a + s, b + s), cv::Point2f(a, b + s)};
    for (int c = 0; c < 4; ++c) code.corners[c] = drawn[(c + quarter) % 4];
    codes.push_back(code);
  }
  return Status::ok();
}

// The photograph's geometry: page px → image px through a bend (the page bows by `bend` px
// across its width) and a homography.
struct Camera {
  cv::Matx33d h;
  double bend = 0, width = 1;
  cv::Point2f forward(cv::Point2f p) const {
    const double v = p.y + bend * std::sin(M_PI * p.x / width);
    const cv::Vec3d q = h * cv::Vec3d(p.x, v, 1);
    return {static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2])};
  }
};

void photograph(const SheetOptions& o, Rng& rng, const cv::Mat& page, Sheet& out) {
  const double target = uniform(rng, o.module_px, 1.5 * o.module_px);
  const double scale = target / kPageModulePx;
  const double w = page.cols, h = page.rows;
  const double rot = uniform(rng, -180, 180), tilt = uniform(rng, 0.0, 0.10);
  // The page's corners turned and scaled about its centre, then each moved by up to `tilt` of
  // the page's size: a camera that does not look straight at it.
  std::vector<cv::Point2f> src = {{0, 0},
                                  {static_cast<float>(w), 0},
                                  {static_cast<float>(w), static_cast<float>(h)},
                                  {0, static_cast<float>(h)}};
  std::vector<cv::Point2f> dst;
  const double c = std::cos(rot * M_PI / 180), s = std::sin(rot * M_PI / 180);
  const double size = std::max(w, h) * scale;
  for (const cv::Point2f& p : src) {
    const double x = (p.x - w / 2) * scale, y = (p.y - h / 2) * scale;
    dst.emplace_back(static_cast<float>(c * x - s * y + uniform(rng, -tilt, tilt) * size),
                     static_cast<float>(s * x + c * y + uniform(rng, -tilt, tilt) * size));
  }
  Camera cam;
  cam.width = w;
  cam.bend = uniform(rng, -1, 1) * o.max_bend * h;
  // The page bowed, then put into a canvas with a margin around it.
  cv::Matx33d hom = cv::getPerspectiveTransform(src, dst);
  cam.h = hom;
  std::vector<cv::Point2f> outline;
  for (int i = 0; i <= 32; ++i) {
    const float t = static_cast<float>(i * w / 32);
    outline.push_back(cam.forward({t, 0}));
    outline.push_back(cam.forward({t, static_cast<float>(h)}));
  }
  const cv::Rect2f box = cv::boundingRect(outline);
  const double pad = 0.04 * std::max(box.width, box.height);
  const cv::Matx33d shift(1, 0, pad - box.x, 0, 1, pad - box.y, 0, 0, 1);
  cam.h = shift * hom;
  const cv::Size canvas(static_cast<int>(box.width + 2 * pad),
                        static_cast<int>(box.height + 2 * pad));
  // Blur (the lens and focus, plus what keeps the reduction from aliasing) on the page, then the
  // inverse map of every image pixel onto it.
  const double blur = uniform(rng, 0.3, 1.0);
  cv::Mat soft;
  cv::GaussianBlur(page, soft, cv::Size(), std::hypot(blur, 0.5) / scale);
  cv::Mat1f map_x(canvas), map_y(canvas);
  const cv::Matx33d inv = cam.h.inv();
  for (int y = 0; y < canvas.height; ++y)
    for (int x = 0; x < canvas.width; ++x) {
      const cv::Vec3d q = inv * cv::Vec3d(x, y, 1);
      const double u = q[0] / q[2], v = q[1] / q[2] - cam.bend * std::sin(M_PI * (q[0] / q[2]) / w);
      map_x(y, x) = static_cast<float>(u);
      map_y(y, x) = static_cast<float>(v);
    }
  cv::Mat img;
  cv::remap(soft, img, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(90));
  // Light: a ramp across the image in a random direction, a glare spot, sensor noise.
  const double light = uniform(rng, 0, 0.5), ramp_dir = uniform(rng, 0, 2 * M_PI);
  const cv::Point2d glare_c(uniform(rng, 0.2, 0.8) * canvas.width,
                            uniform(rng, 0.2, 0.8) * canvas.height);
  const double glare_r = uniform(rng, 0.05, 0.15) * canvas.width, glare = uniform(rng, 60, 160);
  const double noise = uniform(rng, 2, 6);
  cv::Mat grain(canvas, CV_32FC1);
  cv::randn(grain, 0, noise);
  cv::Mat f;
  img.convertTo(f, CV_32FC1);
  const double diag = std::hypot(canvas.width, canvas.height);
  for (int y = 0; y < canvas.height; ++y)
    for (int x = 0; x < canvas.width; ++x) {
      const double along = ((x - canvas.width / 2.0) * std::cos(ramp_dir) +
                            (y - canvas.height / 2.0) * std::sin(ramp_dir)) /
                               diag +
                           0.5;
      const double r2 =
          (std::pow(x - glare_c.x, 2) + std::pow(y - glare_c.y, 2)) / (glare_r * glare_r);
      float& p = f.at<float>(y, x);
      p = static_cast<float>(p * (1 - light * along) + glare * std::exp(-r2 / 2)) +
          grain.at<float>(y, x);
    }
  f.convertTo(img, CV_8UC1);  // saturates: the glare's centre burns out
  const int quality =
      o.jpeg_quality > 0 ? o.jpeg_quality : static_cast<int>(uniform(rng, 60, 95.999));
  cv::imencode(".jpg", img, out.encoded, {cv::IMWRITE_JPEG_QUALITY, quality});
  out.image = cv::imdecode(out.encoded, cv::IMREAD_GRAYSCALE);
  out.extension = "jpg";
  for (SheetCode& code : out.codes)
    for (cv::Point2f& p : code.corners) p = cam.forward(p);
  char text[256];
  std::snprintf(text, sizeof text,
                "%.1f px/module, turned %.0f deg, corners moved up to %.0f %%, bend %.1f %%, blur "
                "%.2f px, light ramp %.0f %%, glare %.0f, noise %.1f, jpeg %d",
                target, rot, 100 * tilt, 100 * cam.bend / h, blur, 100 * light, glare, noise,
                quality);
  out.effects = text;
}

}  // namespace

Status makeSheet(const SheetOptions& o, int index, Sheet& out) {
  if (o.codes < 1 || o.codes > 400)
    return {StatusCode::kInvalidArgument, "codes per page must be 1 to 400"};
  if (o.version_min < 1 || o.version_max > 40 || o.version_min > o.version_max)
    return {StatusCode::kInvalidArgument, "versions must be A-B with 1 <= A <= B <= 40"};
  if (o.max_bend < 0 || o.max_bend > 0.2)
    return {StatusCode::kInvalidArgument, "the bend must be 0 to 20 % of the page"};
  if (o.module_px < 1 || o.module_px > 16)
    return {StatusCode::kInvalidArgument, "pixels per module must be 1 to 16"};
  Rng rng(o.seed * 1000003u + static_cast<uint64_t>(index));
  out = Sheet();
  cv::Mat page;
  const Status st = drawPage(o, index, rng, page, out.codes);
  if (!st) return st;
  if (o.photograph) {
    photograph(o, rng, page, out);
    return Status::ok();
  }
  const double scale = o.module_px / kPageModulePx;
  cv::resize(page, out.image, cv::Size(), scale, scale, cv::INTER_AREA);
  for (SheetCode& code : out.codes)
    for (cv::Point2f& p : code.corners) p *= static_cast<float>(scale);
  cv::imencode(".png", out.image, out.encoded);
  out.extension = "png";
  out.effects = "flat";
  return Status::ok();
}

}  // namespace waymark::dev
