// The E-STOP from every window the console can open (the one list, app/gui/console_windows.h),
// under a real X server (xvfb-run) with the presses made through XTest: for each dialog, file
// chooser, message box, menu, context menu, the floating dock and a drag on the map, Esc, Space
// and a click on the E-STOP button each put ESTOP on the robot's wire and latch it. (During the
// drag the left button is held, so a click is not something the operator can make: Esc and
// Space only.) The list is complete: every menu the window holds is one it opened.
#include <QMenu>
#include <QMenuBar>
#include <QtTest>

#include <set>

#include "estop_everywhere.h"

using namespace waymark;

class EstopEverywhereTest : public QObject, public XConsoleFixture {
  Q_OBJECT

 private slots:
  void initTestCase() { openXConsole(); }
  void cleanupTestCase() { closeXConsole(); }

  void everyWindowStops_data() {
    QTest::addColumn<int>("entry");
    QTest::addColumn<int>("by");
    const auto& list = gui::consoleWindows();
    for (size_t i = 0; i < list.size(); ++i)
      for (StopBy by : {StopBy::kEscape, StopBy::kSpace, StopBy::kClick}) {
        if (by == StopBy::kClick && list[i].kind == gui::ConsoleWindow::Kind::kDrag) continue;
        QTest::newRow(qPrintable(QString("%1 / %2").arg(list[i].name, stopByName(by))))
            << int(i) << int(by);
      }
  }

  void everyWindowStops() {
    QFETCH(int, entry);
    QFETCH(int, by);
    const gui::ConsoleWindow& e = gui::consoleWindows()[size_t(entry)];
    EstopEverywhere drive(*c_, *w_, dpy_);
    QVERIFY(drive.rearm());
    std::string why;
    QPointer<QWidget> opened = drive.open(e, &why);
    if (!opened && !c_->remote() && std::string(e.name) == "Take control question")
      QSKIP("a console that is not remote asks no one for control");
    QVERIFY2(opened, (std::string(e.name) + ": " + why).c_str());
    if (auto* m = qobject_cast<QMenu*>(opened.data())) menus_opened_.insert(m);
    const QRect at = opened->frameGeometry();
    const double ms = drive.press(StopBy(by));
    if (ms < 0) {
      auto* b = w_->findChild<QToolButton*>("estop");
      qInfo("opened at %d,%d %dx%d; the E-STOP at %d,%d %dx%d", at.x(), at.y(), at.width(),
            at.height(), b->mapToGlobal(QPoint()).x(), b->mapToGlobal(QPoint()).y(), b->width(),
            b->height());
    }
    const bool latched = QTest::qWaitFor([&] { return c_->robot().estop_latched; }, 2000);
    drive.close(e, opened);
    QVERIFY2(ms >= 0, "no ESTOP on the wire within 2 s");
    QVERIFY2(latched, "the E-STOP did not latch");
    qInfo("%s, %s: ESTOP on the wire %.2f ms after the press", e.name, stopByName(StopBy(by)), ms);
  }

  void theListHasEveryMenu() {
    // The window's own menus (menu bar, tool buttons); context menus are made as they open.
    for (QMenu* m : w_->findChildren<QMenu*>()) {
      // Qt's own overflow menu of a bar too narrow for its menus (the » button) holds the
      // same menus, which the list opens.
      if (m->title().isEmpty() && m->objectName().isEmpty() && qobject_cast<QMenuBar*>(m->parent()))
        continue;
      QVERIFY2(
          menus_opened_.count(m),
          qPrintable(QString("a menu the list does not open: '%1' '%2', in a %3 '%4'")
                         .arg(m->objectName(), m->title(), m->parent()->metaObject()->className(),
                              m->parent()->objectName())));
    }
  }

 private:
  std::set<QMenu*> menus_opened_;
};

QTEST_MAIN(EstopEverywhereTest)
#include "estop_everywhere_test.moc"
