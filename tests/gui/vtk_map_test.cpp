// The VTK map view on a real X server (run under xvfb-run: Debian's VTK renders only through
// GLX). It must be chosen over the fallback, draw the scene, and turn a click into a goal. And
// the console keeps it out of its main window: the docked map is QPainter's, and the 3D map has
// a window of its own.
#include <QAction>
#include <QOpenGLWidget>
#include <QSignalSpy>
#include <QtTest>

#include "console_fixture.h"
#include "map_view.h"

using namespace waymark;

class VtkMapTest : public QObject, public ConsoleFixture {
  Q_OBJECT
 private slots:
  void theConsoleKeepsOpenGlOutOfItsMainWindow() {
    QStandardPaths::setTestModeEnabled(true);
    if (QGuiApplication::platformName() != "xcb") QSKIP("needs an X server (run under xvfb-run)");
    openConsole(console::ConsoleOptions{});  // simulator
    if (QTest::currentTestFailed()) return;
    // An OpenGL widget anywhere in the window makes every repaint of it a GL composition of the
    // whole window, on the window's thread (the camera's, 30 times a second).
    QCOMPARE(w_->mapView()->backend(), QString("QPainter"));
    QVERIFY(w_->findChildren<QOpenGLWidget*>().isEmpty());
    // The map is drawn (its paints are timed for the window's figures).
    QTRY_VERIFY_WITH_TIMEOUT(w_->mapView()->paints() > 0, 20000);
    // The 3D map: its own window, VTK where OpenGL works, fed the map's scenes.
    auto* orbit = w_->findChild<QAction*>("orbit_map");
    QVERIFY(orbit);
    orbit->trigger();
    QPointer<QWidget> win = w_->findChild<QWidget*>("window_orbit_map");
    QVERIFY(win);
    QVERIFY(win->isWindow());
    QVERIFY(QTest::qWaitForWindowExposed(win.data()));
    auto* view = win->findChild<widgets::MapView*>();
    QVERIFY(view);
    QVERIFY(view->orbit3D());
    QString why;
    QCOMPARE(view->backend(), widgets::openGlUsable(&why) ? QString("VTK") : QString("QPainter"));
    QTRY_VERIFY_WITH_TIMEOUT(view->paints() > 0, 20000);  // a scene came and was drawn
    QVERIFY(w_->findChildren<QOpenGLWidget*>().size() ==
            win->findChildren<QOpenGLWidget*>().size());
    // Closing it unticks "3D map"; ticking again opens a new one.
    QVERIFY(orbit->isChecked());
    win->close();
    QTRY_VERIFY(win.isNull());
    QVERIFY(!orbit->isChecked());
    orbit->trigger();
    QVERIFY(w_->findChild<QWidget*>("window_orbit_map"));
  }
  void cleanup() { stopConsole(); }

  void theVtkViewRendersTheSceneAndTurnsClicksIntoGoals() {
    QString why;
    if (!widgets::openGlUsable(&why)) QSKIP(qPrintable("no OpenGL here: " + why));
    std::unique_ptr<widgets::MapView> v(widgets::createMapView(nullptr, &why));
    QCOMPARE(v->backend(), QString("VTK"));
    v->resize(600, 500);
    v->show();
    QVERIFY(QTest::qWaitForWindowExposed(v.get()));
    widgets::MapScene s;
    s.seq = 1;
    s.bounds = {0, 0, 6, 5};
    s.grid = cv::Mat(50, 60, CV_8U, cv::Scalar(0));  // all free (white)
    s.grid(cv::Rect(20, 15, 20, 20)) = 254;  // a 2 × 2 m occupied block at (2..4, 1.5..3.5)
    s.resolution_m = 0.1;
    s.landmarks.push_back({1, 1, 1, 0, 0.12});
    s.pose = {5, 4, 0};
    v->setScene(s);
    v->resetView();
    QTest::qWait(200);
    const QImage img = v->grab().toImage();
    QVERIFY(!img.isNull());
    // The block is at the centre of the world, hence of the view: dark there, light beside it.
    const QPoint c(img.width() / 2, img.height() / 2);
    QVERIFY2(qGray(img.pixel(c)) < 60,
             qPrintable(QString("centre gray %1").arg(qGray(img.pixel(c)))));
    QVERIFY(qGray(img.pixel(c.x(), c.y() - img.height() * 0.35)) > 150);
    // A click at the centre asks for a goal at the world's centre.
    QSignalSpy spy(v.get(), &widgets::MapView::goalRequested);
    QWidget* gl = v->findChild<QWidget*>();
    QVERIFY(gl);
    QTest::mouseClick(gl, Qt::LeftButton, {}, QPoint(gl->width() / 2, gl->height() / 2));
    QCOMPARE(spy.count(), 1);
    QVERIFY(std::abs(spy.last().at(0).toDouble() - 3.0) < 0.1);
    QVERIFY(std::abs(spy.last().at(1).toDouble() - 2.5) < 0.1);
    // The 3D orbit renders too (landmarks at ceiling height).
    v->setOrbit3D(true);
    QVERIFY(v->orbit3D());
    QVERIFY(!v->grab().toImage().isNull());
  }
};

QTEST_MAIN(VtkMapTest)
#include "vtk_map_test.moc"
