// The robot's two cameras as the operator sets them: for the upward (ceiling) and the forward
// camera, the device or file, the camera_info calibration, the mount and the V4L2 controls.
// Edits a plain value; the window applies it and remembers it.
#pragma once

#include <QDialog>
#include <QString>

class QLineEdit;

namespace waymark::widgets {

struct CameraSetting {
  QString source, calibration, mount, controls;
};

class CameraSettingsDialog : public QDialog {
  Q_OBJECT
 public:
  CameraSettingsDialog(const CameraSetting& ceiling, const CameraSetting& front,
                       QWidget* parent = nullptr);
  CameraSetting ceiling() const;
  CameraSetting front() const;

 private:
  struct Fields {
    QLineEdit *source, *calibration, *mount, *controls;
  };
  Fields addCamera(const QString& title, const CameraSetting& s);
  static CameraSetting read(const Fields& f);
  Fields ceiling_, front_;
};

}  // namespace waymark::widgets
