// The camera panel's image: the live frame (raw, gray or the pipeline's binary image) with the
// pipeline's overlays — finder hits and candidates, posture coloured as the paper does (top-left
// blue, top-right green, bottom-left red), edge points and fitted lines, corners, code outline,
// orientation arrow, the pink-border blob and the decoded text. Wheel zooms at the cursor, drag
// pans, double-click fits. It only draws what it is given.
#pragma once

#include <memory>
#include <optional>

#include <QImage>
#include <QWidget>
#include <opencv2/core.hpp>

#include "vision/qr_pipeline.h"

namespace waymark::widgets {

enum class ImageMode { kRaw = 0, kGray = 1, kBinary = 2, kMask = 3 };

struct OverlayOptions {
  bool hits = true, candidates = true, posture = true, edges = true, outline = true, text = true,
       marker = true;
};

/// A detected pink border, in image px.
struct MarkerOverlay {
  cv::Rect box;
  cv::Point2d centroid;
  cv::Rect inner;
  std::vector<cv::Point> contour;
  cv::Mat mask;  // the pink mask (any scale; shown stretched over the frame in mask view)
};

class CameraView : public QWidget {
  Q_OBJECT
 public:
  explicit CameraView(QWidget* parent = nullptr);
  void setFrame(const cv::Mat& image, const cv::Mat& gray,
                std::shared_ptr<const vision::PipelineTrace> trace);
  void setMarker(std::optional<MarkerOverlay> m);
  void setMode(ImageMode m);
  ImageMode mode() const { return mode_; }
  void setOverlays(const OverlayOptions& o);
  const OverlayOptions& overlays() const { return overlays_; }
  void fit();
  /// How long ago the frame shown arrived, s: from kStaleS on the view is greyed and says its
  /// age (a frozen camera, a lost link, a pause), so an old frame never looks live.
  static constexpr double kStaleS = 0.5;
  void setFrameAge(double age_s);
  bool stale() const { return stale_age_s_ >= 0; }
  double zoom() const { return zoom_; }
  /// Number of items drawn at the last paint, per kind (tests check the overlays are there).
  struct DrawCounts {
    int hits = 0, candidates = 0, postures = 0, edge_points = 0, lines = 0, outlines = 0, texts = 0,
        markers = 0;
  };
  const DrawCounts& lastDrawCounts() const { return counts_; }
  QSize sizeHint() const override { return {640, 480}; }

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;
  void resizeEvent(QResizeEvent*) override;

 private:
  void rebuildImage();
  void paintFrame();
  double stale_age_s_ = -1;  // the age shown (tenths of s), -1 while live
  cv::Mat image_, gray_;
  std::shared_ptr<const vision::PipelineTrace> trace_;
  std::optional<MarkerOverlay> marker_;
  QImage qimage_;
  ImageMode mode_ = ImageMode::kRaw;
  OverlayOptions overlays_;
  double zoom_ = 1;
  QPointF offset_;  // widget position of image (0, 0)
  bool fitted_ = false;
  QPoint drag_;
  DrawCounts counts_;
};

}  // namespace waymark::widgets
