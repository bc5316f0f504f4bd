// The VTK map view (the only file that includes VTK headers), and the choice between it and the
// QPainter fallback.
#include <cmath>

#include <QElapsedTimer>
#include <QGuiApplication>
#include <QMouseEvent>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QTimer>
#include <QVBoxLayout>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkInteractorStyleImage.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include "map_view.h"

namespace waymark::widgets {

bool openGlUsable(QString* why) {
  auto say = [&](const QString& s) {
    if (why) *why = s;
  };
  if (qEnvironmentVariable("WAYMARK_MAP_VIEW") == "painter") {
    say(QStringLiteral("WAYMARK_MAP_VIEW=painter"));
    return false;
  }
  const QString platform = QGuiApplication::platformName();
  if (platform != "xcb") {
    say(QStringLiteral("platform '%1' has no GLX (VTK needs an X server)").arg(platform));
    return false;
  }
  QOpenGLContext ctx;
  QSurfaceFormat fmt = QVTKOpenGLNativeWidget::defaultFormat();
  ctx.setFormat(fmt);
  if (!ctx.create()) {
    say(QStringLiteral("no OpenGL context could be created"));
    return false;
  }
  QOffscreenSurface surface;
  surface.setFormat(ctx.format());
  surface.create();
  if (!ctx.makeCurrent(&surface)) {
    say(QStringLiteral("the OpenGL context could not be made current"));
    return false;
  }
  const auto v = ctx.format().version();
  ctx.doneCurrent();
  if (v < qMakePair(3, 2)) {
    say(QStringLiteral("OpenGL %1.%2 is below the 3.2 VTK needs").arg(v.first).arg(v.second));
    return false;
  }
  say(QStringLiteral("OpenGL %1.%2").arg(v.first).arg(v.second));
  return true;
}

namespace {

/// A polyline/points actor whose geometry is replaced on every update.
struct Layer {
  vtkNew<vtkPolyData> data;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  Layer(vtkRenderer* r, double rgb[3], double width, double point = 0) {
    mapper->SetInputData(data);
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(rgb);
    actor->GetProperty()->SetLineWidth(width);
    if (point > 0) actor->GetProperty()->SetPointSize(point);
    actor->GetProperty()->SetLighting(false);
    r->AddActor(actor);
  }
  /// Polylines (each a vector of xyz) and loose points.
  void set(const std::vector<std::vector<std::array<double, 3>>>& lines,
           const std::vector<std::array<double, 3>>& pts = {}) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> cl, cv;
    for (const auto& line : lines) {
      if (line.size() < 2) continue;
      cl->InsertNextCell(static_cast<vtkIdType>(line.size()));
      for (const auto& q : line) cl->InsertCellPoint(points->InsertNextPoint(q.data()));
    }
    for (const auto& q : pts) {
      const vtkIdType id = points->InsertNextPoint(q.data());
      cv->InsertNextCell(1, &id);
    }
    data->SetPoints(points);
    data->SetLines(cl);
    data->SetVerts(cv);
    data->Modified();
  }
};

std::vector<std::array<double, 3>> circle(double x, double y, double z, double r, int n = 40) {
  std::vector<std::array<double, 3>> c;
  for (int i = 0; i <= n; ++i)
    c.push_back({x + r * std::cos(2 * M_PI * i / n), y + r * std::sin(2 * M_PI * i / n), z});
  return c;
}

class MapVtkView : public MapView {
 public:
  explicit MapVtkView(QWidget* parent) : MapView(parent) {
    auto* lay = new QVBoxLayout(this);
    lay->setContentsMargins(0, 0, 0, 0);
    widget_ = new QVTKOpenGLNativeWidget(this);
    lay->addWidget(widget_);
    widget_->setRenderWindow(window_);
    window_->AddRenderer(renderer_);
    renderer_->SetBackground(0.92, 0.92, 0.94);
    double landmark[3] = {0.3, 0.3, 0.75}, seen[3] = {0.1, 0.65, 0.3}, traj[3] = {0.12, 0.43, 0.86},
           path[3] = {0.9, 0.47, 0}, scan[3] = {0.9, 0.1, 0.1}, robot[3] = {0.08, 0.24, 0.63},
           ell[3] = {0.78, 0, 0.63}, truth[3] = {0.2, 0.2, 0.2}, bounds[3] = {0.25, 0.25, 0.25};
    landmarks_ = std::make_unique<Layer>(renderer_, landmark, 2);
    seen_ = std::make_unique<Layer>(renderer_, seen, 4);
    double flag[3] = {0.82, 0.08, 0.08}, surveyed[3] = {0.85, 0.45, 0.0};
    flagged_ = std::make_unique<Layer>(renderer_, flag, 5);
    survey_ = std::make_unique<Layer>(renderer_, surveyed, 2);
    trajectory_ = std::make_unique<Layer>(renderer_, traj, 2);
    path_ = std::make_unique<Layer>(renderer_, path, 3);
    scan_ = std::make_unique<Layer>(renderer_, scan, 1, 3);
    robot_ = std::make_unique<Layer>(renderer_, robot, 3);
    ellipse_ = std::make_unique<Layer>(renderer_, ell, 2);
    truth_ = std::make_unique<Layer>(renderer_, truth, 1);
    bounds_ = std::make_unique<Layer>(renderer_, bounds, 2);
    for (int i = 0; i < kOthers; ++i) {
      const cv::Vec3b c = robotColour(i + 1);
      double rgb[3] = {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
      others_[i] = std::make_unique<Layer>(renderer_, rgb, 3, 7);
      horizons_[i] = std::make_unique<Layer>(renderer_, rgb, 1.5, 5);
      horizons_[i]->actor->GetProperty()->SetOpacity(0.45);
    }
    widget_->installEventFilter(this);
    setOrbit3D(false);
  }

  QString backend() const override { return QStringLiteral("VTK"); }
  bool orbit3D() const override { return orbit_; }

  void setOrbit3D(bool on) override {
    orbit_ = on;
    vtkRenderWindowInteractor* iren = window_->GetInteractor();
    if (iren) {
      if (on)
        iren->SetInteractorStyle(vtkNew<vtkInteractorStyleTrackballCamera>());
      else
        iren->SetInteractorStyle(vtkNew<vtkInteractorStyleImage>());
    }
    redrawLandmarks();
    resetView();
  }

  void resetView() override {
    user_moved_ = false;
    const cv::Rect2d b = scene_.bounds;
    vtkCamera* cam = renderer_->GetActiveCamera();
    const double cx = b.x + b.width / 2, cy = b.y + b.height / 2;
    if (orbit_) {
      cam->SetParallelProjection(false);
      cam->SetFocalPoint(cx, cy, 0.8);
      cam->SetPosition(cx - 0.9 * b.width, cy - 1.1 * b.height, 4.5);
      cam->SetViewUp(0, 0, 1);
      // From that side, back as far as the whole room (floor to ceiling) needs: the view opened
      // too close, the floor's corners and the far landmarks cut off.
      double room[6] = {b.x, b.x + b.width, b.y, b.y + b.height, 0, scene_.ceiling_height_m};
      renderer_->ResetCamera(room);
    } else {
      cam->SetParallelProjection(true);
      cam->SetFocalPoint(cx, cy, 0);
      cam->SetPosition(cx, cy, 20);
      cam->SetViewUp(0, 1, 0);
      cam->SetParallelScale(0.55 * std::max(b.height, b.width * height() / std::max(1, width())));
    }
    renderer_->ResetCameraClippingRange();
    window_->Render();
  }

  void setScene(const MapScene& s) override {
    const bool first = scene_.seq == 0 && landmark_count_ < 0;
    // The grid texture is the dear part in software GL: at most once a second.
    const bool new_grid = s.grid.data != scene_.grid.data &&
                          (!grid_clock_.isValid() || grid_clock_.elapsed() >= 1000);
    if (new_grid) grid_clock_.restart();
    const bool new_landmarks = s.landmarks.size() != scene_.landmarks.size() ||
                               s.seen_ids != scene_.seen_ids || s.flagged != scene_.flagged;
    const cv::Mat kept_grid = scene_.grid;
    scene_ = s;
    if (new_grid)
      updateGrid();
    else
      scene_.grid = kept_grid.empty() ? s.grid : kept_grid;
    if (new_landmarks || first) redrawLandmarks();
    std::vector<std::vector<std::array<double, 3>>> marks;
    for (const SurveyMark& m : s.survey) {
      std::vector<std::array<double, 3>> sq, el;
      for (const auto& c : m.landmark.corners()) sq.push_back({c.x, c.y, 0.035});
      sq.push_back(sq.front());
      marks.push_back(sq);
      Ellipse2 e = covarianceEllipse(m.covariance);
      e.a *= kSurveyEllipseScale;
      e.b *= kSurveyEllipseScale;
      for (const cv::Point2d& q : ellipsePolyline({m.landmark.x, m.landmark.y}, e, 0.01, 32))
        el.push_back({q.x, q.y, 0.035});
      marks.push_back(el);
    }
    survey_->set(marks);
    const double z = 0.02;
    std::vector<std::array<double, 3>> traj;
    for (const auto& q : s.trajectory) traj.push_back({q.x, q.y, z});
    trajectory_->set({traj});
    std::vector<std::array<double, 3>> path;
    for (const auto& q : s.path) path.push_back({q.x, q.y, z + 0.01});
    std::vector<std::vector<std::array<double, 3>>> path_lines{path};
    if (s.goal) {
      path_lines.push_back(circle(s.goal->x, s.goal->y, z, 0.12));
      path_lines.push_back({{s.goal->x - 0.18, s.goal->y, z}, {s.goal->x + 0.18, s.goal->y, z}});
      path_lines.push_back({{s.goal->x, s.goal->y - 0.18, z}, {s.goal->x, s.goal->y + 0.18, z}});
    }
    path_->set(path_lines);
    std::vector<std::array<double, 3>> scan;
    for (const auto& q : s.scan) scan.push_back({q.x, q.y, 0.3});
    scan_->set({}, scan);
    const double r = s.robot_radius_m;
    robot_->set({circle(s.pose.x, s.pose.y, z, r),
                 {{s.pose.x, s.pose.y, z},
                  {s.pose.x + r * std::cos(s.pose.yaw), s.pose.y + r * std::sin(s.pose.yaw), z}}});
    const cv::Vec3b own = robotColour(s.colour);
    if (s.pose_valid)
      robot_->actor->GetProperty()->SetColor(own[0] / 255.0, own[1] / 255.0, own[2] / 255.0);
    else
      robot_->actor->GetProperty()->SetColor(0.6, 0.35, 0.08);
    // The other robots: a layer each (a pool of kOthers), in the robot's own colour, whichever
    // is picked (robot 1 is one of them while robot 2 is). A ring a quarter larger than the
    // robot: one standing where the picked one stands still shows around it.
    for (int i = 0; i < kOthers; ++i) {
      std::vector<std::vector<std::array<double, 3>>> shape, horizon;
      std::vector<std::array<double, 3>> nodes, horizon_nodes;
      if (i < static_cast<int>(s.others.size())) {
        const OtherRobot& o = s.others[size_t(i)];
        // A fleet vehicle's order: its base in its colour with a dot at each node; the horizon
        // fainter.
        auto route = [z](const std::vector<cv::Point2d>& l, auto& lines, auto& dots) {
          if (l.size() < 2) return;
          lines.emplace_back();
          for (size_t k = 0; k < l.size(); ++k) {
            lines.back().push_back({l[k].x, l[k].y, z});
            if (k > 0) dots.push_back({l[k].x, l[k].y, z});
          }
        };
        route(o.base, shape, nodes);
        route(o.horizon, horizon, horizon_nodes);
        const double ro = 1.25 * r;
        shape.push_back(circle(o.pose.x, o.pose.y, z, ro));
        shape.push_back(
            {{o.pose.x, o.pose.y, z},
             {o.pose.x + ro * std::cos(o.pose.yaw), o.pose.y + ro * std::sin(o.pose.yaw), z}});
        const cv::Vec3b c = robotColour(o.colour);
        others_[i]->actor->GetProperty()->SetColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
        horizons_[i]->actor->GetProperty()->SetColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
      }
      others_[i]->set(shape, nodes);
      horizons_[i]->set(horizon, horizon_nodes);
    }
    if (s.pose_valid) {
      std::vector<std::array<double, 3>> el;
      for (const cv::Point2d& q :
           ellipsePolyline({s.pose.x, s.pose.y}, covarianceEllipse(s.covariance), 0.01))
        el.push_back({q.x, q.y, z + 0.02});
      ellipse_->set({el});
    } else {
      ellipse_->set({});
    }
    if (s.truth)
      truth_->set({circle(s.truth->x, s.truth->y, z, r)});
    else
      truth_->set({});
    const cv::Rect2d b = s.bounds;
    bounds_->set({{{b.x, b.y, 0},
                   {b.x + b.width, b.y, 0},
                   {b.x + b.width, b.y + b.height, 0},
                   {b.x, b.y + b.height, 0},
                   {b.x, b.y, 0}}});
    if (first) resetView();
    QElapsedTimer clock;
    clock.start();
    window_->Render();
    notePaintMs(clock.nsecsElapsed() / 1e6);
  }

 protected:
  void resizeEvent(QResizeEvent* e) override {
    MapView::resizeEvent(e);
    // Fitted again once the render window has taken the new size (it takes it after this
    // event): fitted now, the map kept the scale of the size before (drawn small, off centre,
    // after the window was fitted to the screen at start).
    if (!user_moved_)
      QTimer::singleShot(0, this, [this] {
        if (!user_moved_) resetView();
      });
  }
  bool eventFilter(QObject* o, QEvent* e) override {
    if (o != widget_) return false;
    if (e->type() == QEvent::MouseButtonPress) {
      press_ = static_cast<QMouseEvent*>(e)->pos();
      moved_ = false;
    } else if (e->type() == QEvent::MouseMove) {
      if ((static_cast<QMouseEvent*>(e)->pos() - press_).manhattanLength() > 4)
        moved_ = user_moved_ = true;
    } else if (e->type() == QEvent::Wheel) {
      user_moved_ = true;
    } else if (e->type() == QEvent::MouseButtonRelease) {
      auto* me = static_cast<QMouseEvent*>(e);
      if (me->button() == Qt::LeftButton && !moved_) {
        double x, y;
        if (floorPoint(me->pos(), x, y)) emit goalRequested(x, y);
      }
    }
    return false;
  }

 private:
  /// Intersects the view ray through a widget position with the floor (z = 0).
  bool floorPoint(const QPoint& pos, double& x, double& y) {
    const double dpr = widget_->devicePixelRatioF();
    const double dx = pos.x() * dpr, dy = (widget_->height() - pos.y()) * dpr;
    double p0[4], p1[4];
    renderer_->SetDisplayPoint(dx, dy, 0);
    renderer_->DisplayToWorld();
    renderer_->GetWorldPoint(p0);
    renderer_->SetDisplayPoint(dx, dy, 1);
    renderer_->DisplayToWorld();
    renderer_->GetWorldPoint(p1);
    for (int i = 0; i < 3; ++i) {
      p0[i] /= p0[3];
      p1[i] /= p1[3];
    }
    const double dz = p1[2] - p0[2];
    if (std::abs(dz) < 1e-12) return false;
    const double t = -p0[2] / dz;
    x = p0[0] + t * (p1[0] - p0[0]);
    y = p0[1] + t * (p1[1] - p0[1]);
    return true;
  }

  void updateGrid() {
    if (scene_.grid.empty()) return;
    const int w = scene_.grid.cols, h = scene_.grid.rows;
    vtkNew<vtkImageData> img;
    img->SetDimensions(w, h, 1);
    img->SetSpacing(scene_.resolution_m, scene_.resolution_m, 1);
    img->SetOrigin(scene_.grid_origin.x + scene_.resolution_m / 2,
                   scene_.grid_origin.y + scene_.resolution_m / 2, 0);
    img->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* dst = static_cast<unsigned char*>(img->GetScalarPointer());
    for (int y = 0; y < h; ++y) {  // VTK rows go up in y, like the grid
      const uint8_t* src = scene_.grid.ptr<uint8_t>(y);
      for (int x = 0; x < w; ++x, dst += 3) {
        const uint8_t v = src[x];
        if (v == 255) {
          dst[0] = dst[1] = 200;
          dst[2] = 205;
        } else {
          dst[0] = dst[1] = dst[2] = static_cast<unsigned char>(255 - v);
        }
      }
    }
    grid_actor_->GetMapper()->SetInputData(img);
    grid_actor_->SetPosition(0, 0, -0.01);
    if (!grid_added_) {  // added with its first image: an image actor without input errors
      renderer_->AddViewProp(grid_actor_);
      grid_added_ = true;
    }
  }

  void redrawLandmarks() {
    for (auto& a : labels_) renderer_->RemoveActor(a);
    labels_.clear();
    std::vector<std::vector<std::array<double, 3>>> plain, seen, flagged;
    const double zc = orbit_ ? scene_.ceiling_height_m : 0.03;
    for (const auto& l : scene_.landmarks) {
      std::vector<std::array<double, 3>> sq;
      for (const auto& c : l.corners()) sq.push_back({c.x, c.y, zc});
      sq.push_back(sq.front());
      const bool is_seen =
          std::find(scene_.seen_ids.begin(), scene_.seen_ids.end(), l.id) != scene_.seen_ids.end();
      const bool is_flagged = std::any_of(scene_.flagged.begin(), scene_.flagged.end(),
                                          [&](const auto& f) { return f.first == l.id; });
      (is_flagged ? flagged : is_seen ? seen : plain).push_back(sq);
      vtkNew<vtkBillboardTextActor3D> label;
      label->SetInput((std::to_string(l.id) + (is_flagged ? " !" : "")).c_str());
      label->SetPosition(l.x + 0.1, l.y + 0.1, zc);
      label->GetTextProperty()->SetFontSize(13);
      if (is_flagged)
        label->GetTextProperty()->SetColor(0.8, 0.05, 0.05);
      else
        label->GetTextProperty()->SetColor(0.15, 0.15, 0.4);
      renderer_->AddActor(label);
      labels_.push_back(label);
    }
    landmarks_->set(plain);
    seen_->set(seen);
    flagged_->set(flagged);
    landmark_count_ = static_cast<int>(scene_.landmarks.size());
  }

  QVTKOpenGLNativeWidget* widget_;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkImageActor> grid_actor_;
  std::unique_ptr<Layer> landmarks_, seen_, flagged_, survey_, trajectory_, path_, scan_, robot_,
      ellipse_, truth_, bounds_;
  static constexpr int kOthers = 7;
  std::unique_ptr<Layer> others_[kOthers], horizons_[kOthers];
  std::vector<vtkSmartPointer<vtkBillboardTextActor3D>> labels_;
  MapScene scene_;
  int landmark_count_ = -1;
  bool orbit_ = false, moved_ = false, grid_added_ = false, user_moved_ = false;
  QElapsedTimer grid_clock_;
  QPoint press_;
};

}  // namespace

MapView* createMapView(QWidget* parent, QString* why) {
  QString reason;
  if (openGlUsable(&reason)) {
    if (why) *why = QStringLiteral("VTK (%1)").arg(reason);
    return new MapVtkView(parent);
  }
  if (why) *why = QStringLiteral("QPainter fallback: %1").arg(reason);
  return new MapPainterView(parent);
}

}  // namespace waymark::widgets
