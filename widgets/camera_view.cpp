#include "camera_view.h"

#include <cmath>

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <opencv2/imgproc.hpp>

#include "qt_image.h"

namespace waymark::widgets {

namespace {

const QColor kTopLeft(40, 90, 255), kTopRight(30, 200, 60), kBottomLeft(235, 40, 40);
const QColor kOutline(255, 200, 0), kMarker(255, 60, 200);

QPointF qp(const cv::Point2f& p) {
  return {p.x, p.y};
}

/// A pen `w` screen pixels wide, in image units (`px` is one screen pixel).
QPen imagePen(const QColor& c, double w, double px) {
  QPen pn(c, w * px);
  pn.setCosmetic(false);
  return pn;
}

/// A code's four edges: their points (orange where the line fit took them) and the fitted lines
/// across the span of their points, a little beyond. `ps`: the pass's scale to the image.
void drawEdges(QPainter& p, const vision::CodeTrace& ct, float ps, double px,
               CameraView::DrawCounts& counts) {
  auto pq = [ps](const cv::Point2f& c) { return qp(c * ps); };
  for (const auto* e : {&ct.edges.top, &ct.edges.left, &ct.edges.right, &ct.edges.bottom}) {
    p.setPen(Qt::NoPen);
    for (size_t i = 0; i < e->points.size(); ++i) {
      p.setBrush(i < e->inlier.size() && e->inlier[i] ? QColor(255, 140, 0)
                                                      : QColor(120, 120, 120));
      p.drawEllipse(pq(e->points[i]), 1.2 * px, 1.2 * px);
      ++counts.edge_points;
    }
    if (e->points.size() >= 2) {
      p.setPen(imagePen(QColor(255, 140, 0, 200), 1, px));
      // The fitted line across the span of its points, a little beyond.
      float lo = 1e9f, hi = -1e9f;
      for (const auto& q : e->points) {
        const float t = (q - e->line.point).dot(e->line.dir);
        lo = std::min(lo, t);
        hi = std::max(hi, t);
      }
      const float ext = 0.25f * (hi - lo) + 4;
      p.drawLine(pq(e->line.point + e->line.dir * (lo - ext)),
                 pq(e->line.point + e->line.dir * (hi + ext)));
      ++counts.lines;
    }
  }
}

/// A decoded code's outline, its corners, and an arrow from its centre along the reading
/// direction (top-left → top-right).
void drawOutline(QPainter& p, const std::array<cv::Point2f, 4>& corners, double px) {
  QPolygonF poly;
  for (const auto& c : corners) poly << qp(c);
  p.setBrush(Qt::NoBrush);
  p.setPen(imagePen(kOutline, 2, px));
  p.drawPolygon(poly);
  for (const auto& c : corners) p.drawEllipse(qp(c), 3 * px, 3 * px);
  // Orientation arrow: from the centre along the reading direction (TL → TR).
  const cv::Point2f c = (corners[0] + corners[1] + corners[2] + corners[3]) * 0.25f;
  const cv::Point2f dir = corners[1] - corners[0];
  const float len = std::hypot(dir.x, dir.y);
  if (len > 1) {
    const cv::Point2f u = dir * 0.5f;  // half a side along the reading direction
    const cv::Point2f tip = c + u;
    p.drawLine(qp(c), qp(tip));
    const cv::Point2f n(-u.y, u.x);
    p.drawLine(qp(tip), qp(tip - u * 0.25f + n * 0.15f));
    p.drawLine(qp(tip), qp(tip - u * 0.25f - n * 0.15f));
  }
}

}  // namespace

CameraView::CameraView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(320, 240);
  setMouseTracking(false);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void CameraView::setFrame(const cv::Mat& image, const cv::Mat& gray,
                          std::shared_ptr<const vision::PipelineTrace> trace) {
  const bool size_changed = image.size() != image_.size();
  image_ = image;
  gray_ = gray;
  trace_ = std::move(trace);
  rebuildImage();
  if (size_changed) fitted_ = false;
  update();
}

void CameraView::setMarker(std::optional<MarkerOverlay> m) {
  marker_ = std::move(m);
  if (mode_ == ImageMode::kMask) rebuildImage();
  update();
}

void CameraView::setMode(ImageMode m) {
  mode_ = m;
  rebuildImage();
  update();
}

void CameraView::setOverlays(const OverlayOptions& o) {
  overlays_ = o;
  update();
}

void CameraView::rebuildImage() {
  cv::Mat shown = image_;
  if (mode_ == ImageMode::kGray && !gray_.empty()) shown = gray_;
  if (mode_ == ImageMode::kBinary && trace_ && !trace_->passes.empty() &&
      !trace_->passes.front().binarize.binary.empty()) {
    shown = 255 - trace_->passes.front().binarize.binary;  // 255 = dark in the pipeline
    // Read from the half-size copy: shown at the frame's size, under the frame's overlays.
    if (!image_.empty() && shown.size() != image_.size())
      cv::resize(shown, shown, image_.size(), 0, 0, cv::INTER_NEAREST);
  }
  if (mode_ == ImageMode::kMask) {
    if (marker_ && !marker_->mask.empty() && !image_.empty())
      cv::resize(marker_->mask, shown, image_.size(), 0, 0, cv::INTER_NEAREST);
    else if (!image_.empty())
      shown = cv::Mat::zeros(image_.size(), CV_8U);  // no colour frame, no pink
  }
  qimage_ = toQImage(shown);
}

void CameraView::fit() {
  if (qimage_.isNull()) return;
  zoom_ = std::min(width() / double(qimage_.width()), height() / double(qimage_.height()));
  offset_ =
      QPointF((width() - zoom_ * qimage_.width()) / 2, (height() - zoom_ * qimage_.height()) / 2);
  fitted_ = true;
}

void CameraView::resizeEvent(QResizeEvent*) {
  fitted_ = false;
}

void CameraView::setFrameAge(double age_s) {
  // Redrawn when the state or the shown tenth of a second changes, not every tick.
  const double shown = age_s < kStaleS ? -1 : std::floor(age_s * 10) / 10;
  if (shown == stale_age_s_) return;
  stale_age_s_ = shown;
  update();
}

void CameraView::paintEvent(QPaintEvent*) {
  paintFrame();
  if (stale_age_s_ < 0 || qimage_.isNull()) return;
  // No new frame: the last one greyed, its overlays with it, so that it never looks live.
  QPainter p(this);
  p.fillRect(rect(), QColor(120, 120, 120, 170));
  QFont f = font();
  f.setBold(true);
  f.setPointSizeF(f.pointSizeF() * 1.6);
  p.setFont(f);
  p.setPen(Qt::white);
  p.drawText(rect(), Qt::AlignCenter,
             tr("NO NEW FRAME — the last is %1 s old").arg(stale_age_s_, 0, 'f', 1));
}

void CameraView::paintFrame() {
  QPainter p(this);
  p.fillRect(rect(), QColor(30, 30, 34));
  counts_ = {};
  if (qimage_.isNull()) {
    p.setPen(Qt::lightGray);
    p.drawText(rect(), Qt::AlignCenter, tr("no frame"));
    return;
  }
  if (!fitted_) fit();
  p.translate(offset_);
  p.scale(zoom_, zoom_);
  p.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ < 1);
  p.drawImage(0, 0, qimage_);
  p.setRenderHint(QPainter::Antialiasing);
  const double px = 1.0 / zoom_;  // one screen pixel in image units
  auto pen = [px](const QColor& c, double w) { return imagePen(c, w, px); };
  if (marker_ && overlays_.marker) {
    p.setPen(pen(kMarker, 2));
    p.setBrush(Qt::NoBrush);
    if (!marker_->contour.empty()) {
      QPolygonF poly;
      for (const auto& c : marker_->contour) poly << QPointF(c.x, c.y);
      p.drawPolygon(poly);
    }
    p.drawRect(QRectF(marker_->box.x, marker_->box.y, marker_->box.width, marker_->box.height));
    p.setPen(pen(kMarker.lighter(), 1));
    p.drawRect(
        QRectF(marker_->inner.x, marker_->inner.y, marker_->inner.width, marker_->inner.height));
    p.drawEllipse(QPointF(marker_->centroid.x, marker_->centroid.y), 4 * px, 4 * px);
    ++counts_.markers;
  }
  if (!trace_) return;
  // Pixel-edge convention in the pipeline: pixel i covers [i, i+1), as QPainter draws images.
  // The passes' geometry is in the pixels of the image they read (a half-size copy has half).
  const float ps = static_cast<float>(trace_->pass_scale);
  auto pq = [ps](const cv::Point2f& c) { return qp(c * ps); };
  for (const auto& pass : trace_->passes) {
    if (overlays_.hits) {
      p.setPen(Qt::NoPen);
      p.setBrush(QColor(0, 255, 255, 160));
      for (const auto& h : pass.finders.hits) {
        p.drawEllipse(QPointF(h.x * ps, h.y * ps), 1.5 * px, 1.5 * px);
        ++counts_.hits;
      }
    }
    if (overlays_.candidates) {
      p.setBrush(Qt::NoBrush);
      p.setPen(pen(QColor(0, 220, 255), 1));
      for (const auto& c : pass.finders.candidates) {
        p.drawEllipse(pq(c.centre), 3.5 * c.module_px * ps, 3.5 * c.module_px * ps);
        ++counts_.candidates;
      }
    }
    if (!pass.codes.empty()) break;  // later passes only ran because this one found nothing
  }
  // Per decoded symbol: posture, edges, outline, arrow, text.
  for (size_t k = 0; k < trace_->decoded.size(); ++k) {
    const auto& d = trace_->decoded[k];
    const vision::CodeTrace* ct = trace_->decodedCode(k);
    if (overlays_.edges && ct) drawEdges(p, *ct, ps, px, counts_);
    if (overlays_.outline) {
      drawOutline(p, d.corners, px);
      ++counts_.outlines;
    }
    if (overlays_.posture) {
      const QColor cols[3] = {kTopLeft, kTopRight, kBottomLeft};
      const float r = ct ? 3.5f * ct->posture.module_px * ps : 8.f;
      for (int i = 0; i < 3; ++i) {
        p.setPen(pen(cols[i], 2.5));
        p.drawEllipse(qp(d.finder_centres[i]), r, r);
      }
      ++counts_.postures;
    }
    if (overlays_.text) {
      p.save();
      p.resetTransform();
      const QPointF at = offset_ + QPointF(d.corners[3].x, d.corners[3].y) * zoom_ + QPointF(0, 16);
      QString t = QString::fromStdString(d.text).left(48);
      t.replace('\n', QStringLiteral("⏎"));
      QFont f = font();
      f.setBold(true);
      p.setFont(f);
      const QRectF box = QFontMetricsF(f).boundingRect(t).translated(at).adjusted(-3, -2, 3, 2);
      p.fillRect(box, QColor(0, 0, 0, 170));
      p.setPen(kOutline);
      p.drawText(at, t);
      p.restore();
      ++counts_.texts;
    }
  }
}

void CameraView::wheelEvent(QWheelEvent* e) {
  const double f = std::pow(1.0015, e->angleDelta().y());
  const QPointF at = e->position();
  const double nz = std::clamp(zoom_ * f, 0.1, 40.0);
  offset_ = at - (at - offset_) * (nz / zoom_);
  zoom_ = nz;
  fitted_ = true;
  update();
}

void CameraView::mousePressEvent(QMouseEvent* e) {
  drag_ = e->pos();
}

void CameraView::mouseMoveEvent(QMouseEvent* e) {
  if (!(e->buttons() & Qt::LeftButton)) return;
  offset_ += e->pos() - drag_;
  drag_ = e->pos();
  fitted_ = true;
  update();
}

void CameraView::mouseDoubleClickEvent(QMouseEvent*) {
  fitted_ = false;
  update();
}

}  // namespace waymark::widgets
