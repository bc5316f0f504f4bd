// waymark-cli locate, calibrate and landmarks: the ceiling-landmark tools.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <sys/stat.h>

#include <opencv2/imgproc.hpp>

#include "camera/capture.h"
#include "camera/image_file.h"
#include "cli/cli_common.h"
#include "cli/commands.h"
#include "common/json.h"
#include "decoders/qr_writer.h"
#include "loc/calibration.h"
#include "loc/landmark.h"
#include "loc/pose_from_codes.h"
#include "qr/qr_decoder.h"
#include "vision/qr_pipeline.h"
#include "vision/symbol_render.h"

namespace waymark::cli {

int runLocate(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string camera, mount_s, landmarks, height_s, method = "full";
  bool json = false;
  std::vector<std::string> images;
  while (!a.done() && a.error.empty()) {
    if (a.option("--camera", &camera) || a.option("--mount", &mount_s) ||
        a.option("--landmarks", &landmarks) || a.option("--ceiling-height-m", &height_s) ||
        a.option("--method", &method))
      continue;
    if (a.flag("--json", json)) continue;
    if (a.peek().rfind("--", 0) == 0) {
      a.error = "unknown option " + a.peek();
      break;
    }
    images.push_back(a.next());
  }
  loc::CameraInfo cam;
  loc::Mount mount;
  loc::LandmarkMap map;
  loc::PoseParams pp;
  if (a.error.empty() && (camera.empty() || mount_s.empty()))
    a.error = "--camera and --mount are required";
  if (a.error.empty() && method != "full" && method != "paper")
    a.error = "--method is full or paper";
  if (a.error.empty() && images.empty()) a.error = "no images given";
  if (a.error.empty() && !height_s.empty()) {
    char* end = nullptr;
    pp.ceiling_height_m = std::strtod(height_s.c_str(), &end);
    if (*end || !(pp.ceiling_height_m > 0 && pp.ceiling_height_m < 50))
      a.error = "--ceiling-height-m takes a height in metres";
  }
  Status st;
  if (a.error.empty() && !(st = loc::loadCameraInfo(camera, cam))) a.error = st.text();
  if (a.error.empty() && !(st = loc::parseMount(mount_s, mount))) a.error = st.text();
  if (a.error.empty() && !landmarks.empty() && !(st = map.load(landmarks))) a.error = st.text();
  if (!a.error.empty()) {
    std::cerr << "waymark-cli locate: " << a.error << "\n";
    return kExitUsage;
  }
  bool all_ok = true;
  const vision::QrPipelineParams vp = vision::forPose({});
  for (const std::string& path : images) {
    cv::Mat gray;
    const Status load = dev::loadGrayImage(path, gray);
    loc::PoseEstimate est;
    double ms = 0;
    if (load) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto trace = vision::runQrPipeline(gray, vp);
      const auto obs = loc::observationsFrom(trace.decoded);
      est = method == "paper"
                ? loc::poseFromCodesPaper(obs, cam, mount, landmarks.empty() ? nullptr : &map, pp)
                : loc::poseFromCodesFull(obs, cam, mount, landmarks.empty() ? nullptr : &map, pp);
      ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (!est.status && obs.empty() && !trace.failure.empty())
        est.status = {StatusCode::kNotFound, "no code decoded: " + trace.failure};
    }
    const bool ok = load && est.status;
    all_ok = all_ok && ok;
    const std::string err = !load ? load.message() : est.status.message();
    if (json) {
      std::ostringstream o;
      o << "{\"image\": " << jsonString(path) << ", \"ok\": " << (ok ? "true" : "false");
      if (ok)
        o << ", \"pose\": {\"x_m\": " << jsonNumber(est.pose.x, 4)
          << ", \"y_m\": " << jsonNumber(est.pose.y, 4)
          << ", \"yaw_rad\": " << jsonNumber(est.pose.yaw, 5) << "}";
      o << ", \"codes_used\": " << est.codes_used;
      if (!ok) o << ", \"error\": " << jsonString(err);
      o << ", \"time_ms\": " << jsonNumber(ms, 3) << "}";
      std::cout << o.str() << "\n";
    } else if (ok) {
      std::printf("%s: x %.4f m, y %.4f m, yaw %.2f deg from %d code(s), %.3f ms\n", path.c_str(),
                  est.pose.x, est.pose.y, est.pose.yaw * 180 / M_PI, est.codes_used, ms);
    } else {
      std::printf("%s: FAILED (%s)\n", path.c_str(), err.c_str());
    }
    for (const auto& n : est.notes) std::fprintf(stderr, "  note: %s\n", n.c_str());
  }
  return all_ok ? kExitOk : kExitSomeFailed;
}

int runCalibrate(int argc, char** argv, int first) {
  Args a(argc, argv, first);
  std::string dir, board_s, square_s, out, terms = "auto";
  while (!a.done() && a.error.empty()) {
    if (a.option("--images", &dir) || a.option("--board", &board_s) ||
        a.option("--square-m", &square_s) || a.option("--out", &out) || a.option("--terms", &terms))
      continue;
    a.error = "unknown argument " + a.peek();
  }
  loc::ChessboardSpec board;
  if (a.error.empty() && (dir.empty() || board_s.empty() || square_s.empty() || out.empty()))
    a.error = "--images, --board COLSxROWS, --square-m and --out are required";
  if (a.error.empty() && (std::sscanf(board_s.c_str(), "%dx%d", &board.cols, &board.rows) != 2 ||
                          board.cols < 2 || board.rows < 2 || board.cols > 50 || board.rows > 50))
    a.error = "--board takes inner corners as COLSxROWS, e.g. 9x6";
  loc::CalibrationParams cp;
  if (terms == "k1k2")
    cp.terms = loc::DistortionTerms::kRadial2;
  else if (terms == "k3")
    cp.terms = loc::DistortionTerms::kRadial3;
  else if (terms == "full")
    cp.terms = loc::DistortionTerms::kFull;
  else if (terms != "auto" && a.error.empty())
    a.error = "--terms takes auto, k1k2, k3 or full";
  if (a.error.empty()) {
    board.square_m = std::atof(square_s.c_str());
    if (!(board.square_m > 0 && board.square_m < 1))
      a.error = "--square-m takes metres, e.g. 0.025";
  }
  if (!a.error.empty()) {
    std::cerr << "waymark-cli calibrate: " << a.error << "\n";
    return kExitUsage;
  }
  Status st;
  auto src = dev::openImageFolder(dir, st);
  if (!src) {
    std::cerr << "waymark-cli calibrate: " << st.text() << "\n";
    return kExitUsage;
  }
  std::vector<cv::Mat> grays;
  dev::CameraFrame f;
  while (src->read(f)) {
    cv::Mat g;
    if (f.image.channels() == 3)
      cv::cvtColor(f.image, g, cv::COLOR_BGR2GRAY);
    else
      g = f.image;
    grays.push_back(g);
  }
  const loc::CalibrationResult r = loc::calibrateCamera(grays, board, "waymark", cp);
  for (int v : r.failed_views) std::printf("view %d: no board found\n", v);
  if (!r.status) {
    std::cerr << "waymark-cli calibrate: " << r.status.text() << "\n";
    return kExitSomeFailed;
  }
  for (size_t i = 0; i < r.used_views.size(); ++i)
    std::printf("view %d: %.3f px\n", r.used_views[i], r.per_view_rms_px[i]);
  std::printf("coverage: x %.0f %%, y %.0f %%, size %.0f %%, skew %.0f %%%s%s\n",
              100 * r.coverage.x, 100 * r.coverage.y, 100 * r.coverage.size, 100 * r.coverage.skew,
              r.coverage.complete ? "" : " — ", r.coverage.missing.c_str());
  std::printf("%s\n", loc::describeCalibration(r).c_str());
  st = loc::saveCameraInfo(out, r.camera);
  if (!st) {
    std::cerr << "waymark-cli calibrate: " << st.text() << "\n";
    return kExitSomeFailed;
  }
  std::printf("wrote %s\n", out.c_str());
  return kExitOk;
}

namespace {

// One printable sheet: an A4 page in millimetres, the code at true size with its quiet zone, the
// id, position and an arrow along the reading direction (top-left → top-right finder).
std::string sheetSvg(const qr::BitMatrix& m, const loc::Landmark& l, const std::string& payload,
                     int version, const char* level) {
  const double size_mm = l.size_m * 1000, mod = size_mm / m.dim();
  const double x0 = (210 - size_mm) / 2, y0 = 60;
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"210mm\" height=\"297mm\" viewBox=\"0 0 "
       "210 297\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"210\" height=\"297\" fill=\"#fff\"/>\n"
    << "<!-- quiet zone: 4 modules around the symbol; print at 100 % (no scaling) -->\n"
    << "<rect x=\"" << x0 - 4 * mod << "\" y=\"" << y0 - 4 * mod << "\" width=\""
    << size_mm + 8 * mod << "\" height=\"" << size_mm + 8 * mod
    << "\" fill=\"none\" stroke=\"#bbb\" stroke-width=\"0.2\" stroke-dasharray=\"2 2\"/>\n"
    << "<g fill=\"#000\" shape-rendering=\"crispEdges\">\n";
  for (int y = 0; y < m.dim(); ++y)
    for (int x = 0; x < m.dim(); ++x)
      if (m.get(x, y))
        s << "<rect x=\"" << x0 + x * mod << "\" y=\"" << y0 + y * mod << "\" width=\"" << mod
          << "\" height=\"" << mod << "\"/>\n";
  const double ay = y0 + size_mm + 4 * mod + 15;
  s << "</g>\n"
    << "<g stroke=\"#000\" stroke-width=\"0.8\" fill=\"none\"><line x1=\"" << x0 << "\" y1=\"" << ay
    << "\" x2=\"" << x0 + size_mm << "\" y2=\"" << ay << "\"/><polyline points=\""
    << x0 + size_mm - 5 << "," << ay - 3 << " " << x0 + size_mm << "," << ay << " "
    << x0 + size_mm - 5 << "," << ay + 3 << "\"/></g>\n"
    << "<text x=\"105\" y=\"" << ay + 10
    << "\" font-family=\"sans-serif\" font-size=\"5\" text-anchor=\"middle\">"
    << "reading direction = world heading " << std::lround(l.yaw_rad * 180 / M_PI)
    << " deg</text>\n"
    << "<text x=\"105\" y=\"30\" font-family=\"sans-serif\" font-size=\"9\" "
       "text-anchor=\"middle\">Landmark "
    << l.id << "</text>\n"
    << "<text x=\"105\" y=\"40\" font-family=\"sans-serif\" font-size=\"5\" "
       "text-anchor=\"middle\">x "
    << l.x << " m, y " << l.y << " m, symbol " << size_mm << " mm (finder edge to finder edge), "
    << "version " << version << "-" << level << ", payload " << payload << "</text>\n"
    << "<text x=\"105\" y=\"285\" font-family=\"sans-serif\" font-size=\"4\" "
       "text-anchor=\"middle\">"
    << "Mount face down on the ceiling; the arrow points along the code's reading "
       "direction.</text>\n"
    << "</svg>\n";
  return s.str();
}

}  // namespace

namespace {

struct LandmarksOptions {
  std::vector<loc::Landmark> codes;
  std::string out;
  bool id_only = false;
};

/// The codes to print: a grid (--rows, --cols …) or a landmark map's (--map, a survey's).
bool readLandmarksOptions(int argc, char** argv, int first, LandmarksOptions& o) {
  Args a(argc, argv, first);
  std::string rows_s, cols_s, spacing_s = "1.40", size_s = "0.12", origin_s = "0,0", yaw_s = "0",
                              map_path;
  while (!a.done() && a.error.empty()) {
    if (a.option("--rows", &rows_s) || a.option("--cols", &cols_s) ||
        a.option("--spacing-m", &spacing_s) || a.option("--size-m", &size_s) ||
        a.option("--origin", &origin_s) || a.option("--yaw", &yaw_s) || a.option("--out", &o.out) ||
        a.option("--map", &map_path))
      continue;
    if (a.flag("--id-only", o.id_only)) continue;
    a.error = "unknown argument " + a.peek();
  }
  if (a.error.empty() && o.out.empty()) a.error = "--out DIR is required";
  if (a.error.empty() && map_path.empty() == rows_s.empty())
    a.error = "give --rows and --cols (a grid) or --map FILE (a survey's), not both";
  if (a.error.empty() && !map_path.empty()) {
    loc::LandmarkMap m;
    if (const Status st = m.load(map_path); !st) a.error = st.text();
    for (const auto& [id, l] : m.all()) o.codes.push_back(l);
  } else if (a.error.empty()) {
    int rows = 0, cols = 0;
    double spacing = 0, size = 0, ox = 0, oy = 0, yaw = 0;
    if (!parseInt(rows_s, 1, 100, rows) || !parseInt(cols_s, 1, 100, cols))
      a.error = "--rows and --cols take 1..100";
    spacing = std::atof(spacing_s.c_str());
    size = std::atof(size_s.c_str());
    yaw = std::atof(yaw_s.c_str());
    if (!a.error.empty()) {
    } else if (std::sscanf(origin_s.c_str(), "%lf,%lf", &ox, &oy) != 2) {
      a.error = "--origin takes X,Y";
    } else if (!(spacing > 0 && size > 0 && size < spacing)) {
      a.error = "need 0 < size < spacing";
    } else if (!(yaw > -360 && yaw < 360)) {
      a.error = "--yaw takes degrees in (-360, 360)";
    }
    for (int r = 0; a.error.empty() && r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        o.codes.push_back({r * cols + c + 1, ox + c * spacing, oy + r * spacing,
                           std::lround(yaw) * M_PI / 180, size});
  }
  if (!a.error.empty()) {
    std::cerr << "waymark-cli landmarks: " << a.error << "\n";
    return false;
  }
  return true;
}

}  // namespace

int runLandmarks(int argc, char** argv, int first) {
  LandmarksOptions o;
  if (!readLandmarksOptions(argc, argv, first, o)) return kExitUsage;
  const std::string& out = o.out;
  ::mkdir(out.c_str(), 0755);
  loc::LandmarkMap map;
  std::ofstream payloads(out + "/payloads.txt");
  if (!payloads) {
    std::cerr << "waymark-cli landmarks: cannot write into " << out << "\n";
    return kExitUsage;
  }
  for (const loc::Landmark& l : o.codes) {
    loc::LandmarkPayload pl{l.id, std::lround(l.x * 100), std::lround(l.y * 100),
                            std::lround(l.yaw_rad * 180 / M_PI)};
    pl.has_position = !o.id_only;
    const std::string payload = loc::formatLandmarkPayload(pl);
    qr::BitMatrix best;
    qr::EcLevel level = qr::EcLevel::kM;
    if (!dev::writeQrLargestModules(payload, best, &level)) {
      std::cerr << "waymark-cli landmarks: cannot encode " << payload << "\n";
      return kExitSomeFailed;
    }
    const int best_v = qr::versionForDimension(best.dim());
    const char* best_level = qr::ecLevelName(level);
    // Self-check: the sheet's symbol must decode to its payload.
    const auto check = qr::decodeBitMatrix(best);
    if (!check.status || check.content.text != payload) {
      std::cerr << "waymark-cli landmarks: self-check failed for " << payload << "\n";
      return kExitSomeFailed;
    }
    map.add(l);
    payloads << payload << "\n";
    std::ofstream(out + "/landmark_" + std::to_string(l.id) + ".svg")
        << sheetSvg(best, l, payload, best_v, best_level);
  }
  const Status st = map.save(out + "/landmarks.yaml");
  if (!st) {
    std::cerr << "waymark-cli landmarks: " << st.text() << "\n";
    return kExitSomeFailed;
  }
  std::printf("wrote %zu sheets, payloads.txt and landmarks.yaml to %s\n", o.codes.size(),
              out.c_str());
  return kExitOk;
}

}  // namespace waymark::cli
