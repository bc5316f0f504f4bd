#include "camera_settings_dialog.h"

#include "file_chooser.h"

#include <QDialogButtonBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QToolButton>
#include <QVBoxLayout>

namespace waymark::widgets {

CameraSettingsDialog::CameraSettingsDialog(const CameraSetting& ceiling, const CameraSetting& front,
                                           QWidget* parent)
    : QDialog(parent) {
  setWindowTitle(tr("Cameras"));
  auto* lay = new QVBoxLayout(this);
  setLayout(lay);
  ceiling_ = addCamera(tr("Upward camera (ceiling landmarks)"), ceiling);
  front_ = addCamera(tr("Forward camera (wall target)"), front);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Apply"));
  lay->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
}

CameraSettingsDialog::Fields CameraSettingsDialog::addCamera(const QString& title,
                                                             const CameraSetting& s) {
  auto* box = new QGroupBox(title);
  auto* form = new QFormLayout(box);
  Fields f{new QLineEdit(s.source), new QLineEdit(s.calibration), new QLineEdit(s.mount),
           new QLineEdit(s.controls)};
  f.source->setPlaceholderText(
      "/dev/video0, an index, a video file or an image folder (empty: none)");
  f.calibration->setPlaceholderText("camera_info YAML");
  f.mount->setPlaceholderText("x,y,z,roll,pitch,yaw (m, deg)");
  f.controls->setPlaceholderText("size=1280x960,fps=30,exposure=auto|MS,gain=G,focus=auto|V");
  auto* browse = new QToolButton;
  browse->setText("…");
  browse->setObjectName("camera_info_browse");
  connect(browse, &QToolButton::clicked, this, [this, e = f.calibration] {
    openFileChooser(
        this,
        {"chooser_camera_info", tr("camera_info"), e->text(), tr("YAML (*.yaml *.yml)"), false},
        [e](const QString& p) { e->setText(p); });
  });
  auto* crow = new QHBoxLayout;
  crow->addWidget(f.calibration, 1);
  crow->addWidget(browse);
  form->addRow(tr("Device"), f.source);
  form->addRow(tr("Calibration"), crow);
  form->addRow(tr("Mount"), f.mount);
  form->addRow(tr("Controls"), f.controls);
  layout()->addWidget(box);
  return f;
}

CameraSetting CameraSettingsDialog::read(const Fields& f) {
  return {f.source->text().trimmed(), f.calibration->text().trimmed(), f.mount->text().trimmed(),
          f.controls->text().trimmed()};
}

CameraSetting CameraSettingsDialog::ceiling() const {
  return read(ceiling_);
}
CameraSetting CameraSettingsDialog::front() const {
  return read(front_);
}

}  // namespace waymark::widgets
