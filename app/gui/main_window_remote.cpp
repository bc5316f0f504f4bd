// The window attached to robots over the network (waymark --agent URL …): which robot the panels
// show and the operator drives (each in its colour on the map), taking and releasing control of
// Waymark's agent (taking it from another console asks first), and recording on the robot.
#include <QComboBox>
#include <QLabel>
#include <QMessageBox>
#include <QPainter>
#include <QToolBar>

#include "bus/topics.h"
#include "device_panels.h"
#include "gui/main_window.h"
#include "map/map_scene.h"

namespace waymark::gui {

void MainWindow::buildRemote(QToolBar* tb) {
  tb->addSeparator();
  const std::vector<std::string> robots = c_.drive().robots();
  if (robots.size() > 1) {
    auto* pick = new QComboBox;
    pick->setObjectName("robot_picker");
    pick->setToolTip(
        tr("The robot the panels show and the operator drives; the others are on the map in their "
           "colours"));
    for (size_t i = 0; i < robots.size(); ++i) {
      QPixmap swatch(12, 12);
      const cv::Vec3b c = map::robotColour(static_cast<int>(i));
      swatch.fill(QColor(c[0], c[1], c[2]));
      QString url = QString::fromStdString(robots[i]);
      url.remove(QRegularExpression("[?&]token=[^&]*"));  // a secret: not on the screen
      pick->addItem(QIcon(swatch), tr("robot %1 — %2").arg(i + 1).arg(url));
    }
    pick->setCurrentIndex(c_.drive().activeRobot());
    connect(pick, qOverload<int>(&QComboBox::currentIndexChanged), this,
            [this](int i) { c_.drive().selectRobot(i); });
    tb->addWidget(new QLabel(tr(" Robot ")));
    tb->addWidget(pick);
    robot_picker_ = pick;
    for (int i = 0; i < pick->count(); ++i) pick->setItemData(i, pick->itemText(i), Qt::UserRole);
    // The E-STOP (button, Esc, Space) stops the whole fleet; this stops the picked robot alone.
    auto* stop_one = tb->addAction(tr("Stop picked"));
    stop_one->setObjectName("estop_picked");
    stop_one->setToolTip(
        tr("E-STOP only the robot picked here (the red E-STOP stops every robot)"));
    connect(stop_one, &QAction::triggered, this, [this] {
      c_.drive().estop(console::ConsoleController::EstopScope::kPicked);
      teleop_->releaseAll();
    });
  }
  auto* take = tb->addAction(tr("Take control"));
  take->setToolTip(tr("Drive this robot: Waymark's agent gives control to one console at a time"));
  take->setObjectName("take_control");
  connect(take, &QAction::triggered, this, [this] {
    const console::RemoteStatus s = c_.drive().remoteStatus();
    if (s.control.rfind("console ", 0) == 0)
      askTakeControl(QString::fromStdString(s.control));
    else
      c_.drive().callRobotService(bus::kTakeControl);
  });
  auto* release = tb->addAction(tr("Release control"));
  connect(release, &QAction::triggered, this,
          [this] { c_.drive().callRobotService(bus::kReleaseControl); });
  auto* record = tb->addAction(tr("Record on robot"));
  record->setCheckable(true);
  record->setToolTip(
      tr("Record on the robot's own computer (waymark-agent --record-dir); Record records here"));
  connect(record, &QAction::toggled, this, [this](bool on) {
    c_.drive().callRobotService(on ? bus::kRecordStart : bus::kRecordStop);
  });
}

void MainWindow::refreshFleet() {
  if (!robot_picker_) return;
  const std::vector<bool> latches = c_.drive().robotLatches();
  for (int i = 0; i < robot_picker_->count() && i < static_cast<int>(latches.size()); ++i) {
    const QString base = robot_picker_->itemData(i, Qt::UserRole).toString();
    const QString text = latches[size_t(i)] ? base + tr(" — E-STOP LATCHED") : base;
    if (robot_picker_->itemText(i) != text) robot_picker_->setItemText(i, text);
  }
}

QWidget* MainWindow::askTakeControl(const QString& holder) {
  if (!c_.remote()) return nullptr;
  // Not modal: the E-STOP stays live while the operator decides.
  auto* box = new QMessageBox(
      QMessageBox::Question, tr("Take control"),
      tr("%1 drives this robot now. Take control from it? Its teleop ends and the robot stops.")
          .arg(holder),
      QMessageBox::Yes | QMessageBox::No, this);
  box->setObjectName("dialog_take_control");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setModal(false);
  connect(box, &QMessageBox::finished, this, [this, box] {
    if (box->clickedButton() == box->button(QMessageBox::Yes))
      c_.drive().callRobotService(bus::kTakeControl);
  });
  box->show();
  return box;
}

}  // namespace waymark::gui
