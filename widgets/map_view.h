// The map: occupancy grid, landmarks with ids, robot pose, footprint and uncertainty, trajectory,
// the latest laser scan, the planned path and goal. Two views draw the same MapScene: a QPainter
// view, top-down, which the console docks (the main window then holds no OpenGL widget, whose
// composition would cost every repaint of it), and the VTK view (top-down 2D with pan/zoom, or a
// 3D orbit that shows the ceiling landmarks at height), which the console opens in a window of
// its own for the orbit, where an OpenGL context can be made (Debian's VTK renders only through
// GLX; offscreen Qt has none). A click (without dragging) on the floor asks for a goal there.
#pragma once

#include <algorithm>
#include <cstdint>

#include <QString>
#include <QWidget>

#include "map/map_scene.h"

namespace waymark::widgets {

// The scene is core's (map/map_scene.h); the views draw it under these names.
using map::covarianceEllipse;
using map::Ellipse2;
using map::ellipsePolyline;
using map::gridImage;
using map::kSurveyEllipseScale;
using map::MapScene;
using map::OtherRobot;
using map::robotColour;
using map::SurveyMark;

class MapView : public QWidget {
  Q_OBJECT
 public:
  using QWidget::QWidget;
  virtual void setScene(const MapScene& scene) = 0;
  virtual void setOrbit3D(bool on) = 0;
  virtual bool orbit3D() const = 0;
  virtual QString backend() const = 0;
  /// Recentre on the whole world.
  virtual void resetView() = 0;
  /// The longest time one paint of this view took on the window's thread since the last call,
  /// ms (a view that draws inside setScene reports that time here too).
  double takeMaxPaintMs() {
    const double m = max_paint_ms_;
    max_paint_ms_ = 0;
    return m;
  }
  /// How many times this view has drawn a scene.
  uint64_t paints() const { return paints_; }

 signals:
  void goalRequested(double x_m, double y_m);

 protected:
  void notePaintMs(double ms) {
    max_paint_ms_ = std::max(max_paint_ms_, ms);
    ++paints_;
  }

 private:
  double max_paint_ms_ = 0;
  uint64_t paints_ = 0;
};

/// The VTK view when it can render here, else the QPainter view; `why` says which and why.
/// WAYMARK_MAP_VIEW=painter forces the fallback.
MapView* createMapView(QWidget* parent, QString* why = nullptr);

/// True when an OpenGL context can be created and made current on this platform (xcb + GLX).
bool openGlUsable(QString* why = nullptr);

class MapPainterView : public MapView {
  Q_OBJECT
 public:
  explicit MapPainterView(QWidget* parent = nullptr);
  void setScene(const MapScene& scene) override;
  void setOrbit3D(bool on) override {
    orbit_ = on;
    update();
  }
  bool orbit3D() const override { return orbit_; }
  QString backend() const override { return QStringLiteral("QPainter"); }
  void resetView() override {
    fitted_ = user_moved_ = false;
    update();
  }
  /// World → widget and back (tests click through these).
  QPointF toWidget(double x, double y) const;
  QPointF toWorld(const QPointF& w) const;
  QSize sizeHint() const override { return {500, 420}; }

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void resizeEvent(QResizeEvent*) override { fitted_ = false; }

 private:
  void fit();
  void paintScene();
  MapScene scene_;
  QImage grid_;
  uint64_t grid_seq_ = ~0ull;
  double scale_ = 50;  // px per metre
  QPointF centre_;     // world point at the widget centre
  bool fitted_ = false, orbit_ = false, dragged_ = false, user_moved_ = false;
  QPoint press_, last_;
};

}  // namespace waymark::widgets
