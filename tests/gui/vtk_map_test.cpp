// The VTK map view on a real X server (run under xvfb-run: Debian's VTK renders only through
// GLX). It must be chosen over the fallback, draw the scene, and turn a click into a goal.
#include <QSignalSpy>
#include <QtTest>

#include "map_view.h"

using namespace waymark;

class VtkMapTest : public QObject {
  Q_OBJECT
 private slots:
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
