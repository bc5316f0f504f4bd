#include <cmath>

#include <QElapsedTimer>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>

#include "map_view.h"
#include "qt_image.h"

namespace waymark::widgets {

MapPainterView::MapPainterView(QWidget* parent) : MapView(parent) {
  setMinimumSize(240, 180);
}

void MapPainterView::setScene(const MapScene& scene) {
  const bool new_grid = scene.grid.data != scene_.grid.data || grid_.isNull();
  // Fitted again to a world of other bounds (the first scene's, after the empty one the view
  // was first painted with), unless the operator has moved the view.
  if (scene.bounds != scene_.bounds && !user_moved_) fitted_ = false;
  scene_ = scene;
  if (new_grid) grid_ = toQImage(gridImage(scene_));
  update();
}

void MapPainterView::fit() {
  const cv::Rect2d b = scene_.bounds;
  scale_ = std::min(width() / std::max(0.5, b.width), height() / std::max(0.5, b.height)) * 0.95;
  centre_ = QPointF(b.x + b.width / 2, b.y + b.height / 2);
  fitted_ = true;
}

QPointF MapPainterView::toWidget(double x, double y) const {
  return {width() / 2.0 + (x - centre_.x()) * scale_, height() / 2.0 - (y - centre_.y()) * scale_};
}

QPointF MapPainterView::toWorld(const QPointF& w) const {
  return {centre_.x() + (w.x() - width() / 2.0) / scale_,
          centre_.y() - (w.y() - height() / 2.0) / scale_};
}

namespace {

/// The laser's occupancy grid (its image's row 0 is the top, the highest y), the world's bounds
/// and a 1 m grid; in the world transform (metres, y up; `px` is one pixel).
void drawGridAndBounds(QPainter& p, const MapScene& scene, const QImage& grid, double px) {
  if (!grid.isNull()) {
    const QRectF r(scene.grid_origin.x, scene.grid_origin.y, grid.width() * scene.resolution_m,
                   grid.height() * scene.resolution_m);
    // The image's row 0 is the top (highest y): flip it back into the y-up world.
    p.save();
    p.translate(r.left(), r.bottom());
    p.scale(1, -1);
    p.drawImage(QRectF(0, 0, r.width(), r.height()), grid);
    p.restore();
  }
  // World bounds and a 1 m grid.
  p.setPen(QPen(QColor(0, 0, 0, 30), px));
  const cv::Rect2d b = scene.bounds;
  for (double x = std::ceil(b.x); x <= b.x + b.width; x += 1)
    p.drawLine(QPointF(x, b.y), QPointF(x, b.y + b.height));
  for (double y = std::ceil(b.y); y <= b.y + b.height; y += 1)
    p.drawLine(QPointF(b.x, y), QPointF(b.x + b.width, y));
  p.setPen(QPen(QColor(60, 60, 60), 2 * px));
  p.setBrush(Qt::NoBrush);
  p.drawRect(QRectF(b.x, b.y, b.width, b.height));
}

/// The landmarks (green once seen, red when the map check flags them), the trajectory, the
/// planned path, the goal and the scan.
void drawLandmarksAndPaths(QPainter& p, const MapScene& scene, double px) {
  // Landmarks.
  for (const auto& l : scene.landmarks) {
    const bool seen =
        std::find(scene.seen_ids.begin(), scene.seen_ids.end(), l.id) != scene.seen_ids.end();
    const bool flagged = std::any_of(scene.flagged.begin(), scene.flagged.end(),
                                     [&](const auto& f) { return f.first == l.id; });
    QPolygonF poly;
    for (const auto& c : l.corners()) poly << QPointF(c.x, c.y);
    p.setPen(QPen(flagged ? QColor(210, 20, 20)
                  : seen  ? QColor(0, 150, 60)
                          : QColor(70, 70, 160),
                  (flagged ? 4 : 2) * px));
    p.setBrush(flagged ? QColor(240, 60, 60, 120)
               : seen  ? QColor(60, 220, 110, 120)
                       : QColor(120, 120, 220, 70));
    p.drawPolygon(poly);
    if (flagged) p.drawEllipse(QPointF(l.x, l.y), 14 * px, 14 * px);
  }
  // A survey in progress: each code where it is surveyed, its 2σ ellipse drawn
  // kSurveyEllipseScale times larger; red while it still wants views.
  for (const SurveyMark& m : scene.survey) {
    QPolygonF sq, el;
    for (const auto& c : m.landmark.corners()) sq << QPointF(c.x, c.y);
    Ellipse2 e = covarianceEllipse(m.covariance);
    e.a *= kSurveyEllipseScale;
    e.b *= kSurveyEllipseScale;
    for (const cv::Point2d& q : ellipsePolyline({m.landmark.x, m.landmark.y}, e, 3 * px, 32))
      el << QPointF(q.x, q.y);
    const QColor c = m.wanted ? QColor(210, 40, 40) : QColor(220, 120, 0);
    p.setPen(QPen(c, (m.anchored ? 3 : 1.5) * px));
    p.setBrush(Qt::NoBrush);
    p.drawPolygon(sq);
    p.drawPolygon(el);
  }
  // Trajectory.
  if (scene.trajectory.size() > 1) {
    QPainterPath path;
    path.moveTo(scene.trajectory[0].x, scene.trajectory[0].y);
    for (const auto& q : scene.trajectory) path.lineTo(q.x, q.y);
    p.setPen(QPen(QColor(30, 110, 220), 2 * px));
    p.setBrush(Qt::NoBrush);
    p.drawPath(path);
  }
  // Planned path and goal.
  if (scene.path.size() > 1) {
    QPainterPath path;
    path.moveTo(scene.path[0].x, scene.path[0].y);
    for (const auto& q : scene.path) path.lineTo(q.x, q.y);
    p.setPen(QPen(QColor(230, 120, 0), 3 * px, Qt::DashLine));
    p.drawPath(path);
  }
  if (scene.goal) {
    p.setPen(QPen(QColor(230, 120, 0), 2 * px));
    p.drawEllipse(QPointF(scene.goal->x, scene.goal->y), 8 * px, 8 * px);
    p.drawLine(QPointF(scene.goal->x - 12 * px, scene.goal->y),
               QPointF(scene.goal->x + 12 * px, scene.goal->y));
    p.drawLine(QPointF(scene.goal->x, scene.goal->y - 12 * px),
               QPointF(scene.goal->x, scene.goal->y + 12 * px));
  }
  // Laser scan.
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(230, 30, 30));
  for (const auto& q : scene.scan) p.drawEllipse(QPointF(q.x, q.y), 1.6 * px, 1.6 * px);
}

/// The ground truth, the other robots, this robot and its pose's covariance ellipse.
void drawRobots(QPainter& p, const MapScene& scene, double px) {
  // Ground truth (simulator) as a thin outline.
  auto robotShape = [&](const loc::Pose2D& q, const QPen& pen, const QBrush& brush,
                        double scale = 1) {
    const double r = scale * scene.robot_radius_m;
    p.setPen(pen);
    p.setBrush(brush);
    p.drawEllipse(QPointF(q.x, q.y), r, r);
    p.drawLine(QPointF(q.x, q.y), QPointF(q.x + r * std::cos(q.yaw), q.y + r * std::sin(q.yaw)));
  };
  if (scene.truth)
    robotShape(*scene.truth, QPen(QColor(0, 0, 0, 120), 1 * px, Qt::DotLine), Qt::NoBrush);
  auto colour = [](int index, int alpha = 255) {
    const cv::Vec3b c = robotColour(index);
    return QColor(c[0], c[1], c[2], alpha);
  };
  // The others a quarter larger: one standing where the picked robot stands still shows, as a
  // ring around it.
  // A fleet vehicle's order: the base solid, the horizon dashed, a dot at each node.
  for (const OtherRobot& o : scene.others) {
    for (const auto* line : {&o.base, &o.horizon}) {
      if (line->size() < 2) continue;
      QPolygonF poly;
      for (const cv::Point2d& pt : *line) poly << QPointF(pt.x, pt.y);
      p.setPen(QPen(colour(o.colour, line == &o.base ? 230 : 140), (line == &o.base ? 2 : 1.5) * px,
                    line == &o.base ? Qt::SolidLine : Qt::DashLine));
      p.setBrush(Qt::NoBrush);
      p.drawPolyline(poly);
      p.setBrush(colour(o.colour, 200));
      for (size_t i = 1; i < line->size(); ++i)
        p.drawEllipse(QPointF((*line)[i].x, (*line)[i].y), 0.04, 0.04);
    }
  }
  for (const OtherRobot& o : scene.others)
    robotShape(
        o.pose,
        QPen(colour(o.colour, o.live ? 255 : 110), 2 * px, o.live ? Qt::SolidLine : Qt::DashLine),
        colour(o.colour, o.live ? 70 : 25), 1.25);
  robotShape(scene.pose,
             QPen(scene.pose_valid ? colour(scene.colour) : QColor(150, 90, 20), 2 * px),
             scene.pose_valid ? colour(scene.colour, 90) : QColor(230, 170, 60, 90));
  if (scene.pose_valid) {
    const Ellipse2 e = covarianceEllipse(scene.covariance);
    p.save();
    p.translate(scene.pose.x, scene.pose.y);
    p.rotate(e.angle_rad * 180 / M_PI);
    p.setPen(QPen(QColor(200, 0, 160), 1.5 * px));
    p.setBrush(Qt::NoBrush);
    // At least 3 px so a centimetre ellipse stays visible.
    p.drawEllipse(QPointF(0, 0), std::max(e.a, 3 * px), std::max(e.b, 3 * px));
    p.restore();
  }
}

}  // namespace

void MapPainterView::paintEvent(QPaintEvent*) {
  QElapsedTimer clock;
  clock.start();
  paintScene();
  notePaintMs(clock.nsecsElapsed() / 1e6);
}

void MapPainterView::paintScene() {
  if (!fitted_) fit();
  QPainter p(this);
  p.fillRect(rect(), QColor(236, 236, 240));
  p.setRenderHint(QPainter::Antialiasing);
  // World transform: metres, y up.
  p.save();
  p.translate(width() / 2.0, height() / 2.0);
  p.scale(scale_, -scale_);
  p.translate(-centre_.x(), -centre_.y());
  const double px = 1.0 / scale_;
  drawGridAndBounds(p, scene_, grid_, px);
  drawLandmarksAndPaths(p, scene_, px);
  drawRobots(p, scene_, px);
  p.restore();
  // Landmark ids (screen-space text).
  QFont f = font();
  f.setPointSizeF(f.pointSizeF() * 0.85);
  p.setFont(f);
  p.setPen(QColor(40, 40, 100));
  for (const auto& l : scene_.landmarks)
    p.drawText(toWidget(l.x, l.y) + QPointF(6, -6), QString::number(l.id));
  for (const OtherRobot& o : scene_.others) {
    const cv::Vec3b c = robotColour(o.colour);
    p.setPen(QColor(c[0], c[1], c[2]));
    p.drawText(toWidget(o.pose.x, o.pose.y) + QPointF(10, 14),
               QString::fromStdString(o.name) + (o.live ? "" : tr(" (lost)")));
  }
  const QString mode =
      orbit_ ? tr("QPainter view: 3D orbit needs OpenGL — top-down shown") : QString();
  p.setPen(QColor(60, 60, 60));
  p.drawText(QRectF(6, 4, width() - 12, 18), Qt::AlignLeft,
             tr("pose %1 · navigation %2  %3")
                 .arg(scene_.pose_valid ? tr("fused") : tr("odometry only"))
                 .arg(QString::fromUtf8(plan::navStateName(scene_.nav_state)))
                 .arg(mode));
}

void MapPainterView::wheelEvent(QWheelEvent* e) {
  const QPointF at = toWorld(e->position());
  scale_ = std::clamp(scale_ * std::pow(1.0015, e->angleDelta().y()), 5.0, 2000.0);
  const QPointF after = toWorld(e->position());
  centre_ += at - after;
  user_moved_ = true;
  update();
}

void MapPainterView::mousePressEvent(QMouseEvent* e) {
  press_ = last_ = e->pos();
  dragged_ = false;
}

void MapPainterView::mouseMoveEvent(QMouseEvent* e) {
  if (!(e->buttons() & Qt::LeftButton)) return;
  if ((e->pos() - press_).manhattanLength() > 4) dragged_ = user_moved_ = true;
  const QPointF d = e->pos() - last_;
  centre_ -= QPointF(d.x() / scale_, -d.y() / scale_);
  last_ = e->pos();
  update();
}

void MapPainterView::mouseReleaseEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || dragged_) return;
  const QPointF w = toWorld(e->pos());
  emit goalRequested(w.x(), w.y());
}

}  // namespace waymark::widgets
