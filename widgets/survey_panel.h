// The Survey panel (the console's Survey mode): Start and Stop, what the survey holds (frames,
// codes, the odometry's scale errors, what fixes the frame), a row per code (its σ, views, the
// sides it was seen from, what it still wants), and Save… and Use. It draws what it is given and
// asks; the window acts.
#pragma once

#include <QString>
#include <QWidget>

#include "survey/survey.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace waymark::widgets {

class SurveyPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SurveyPanel(QWidget* parent = nullptr);
  /// The survey's state: running or not, the status line, the last result (nullptr: none yet).
  /// `available` false: this console has no ceiling frames of its own (a remote robot).
  void setState(bool available, bool active, const QString& status,
                const survey::SurveyResult* result);
  int rows() const;
  QString cell(int row, int column) const;
  QString advice() const;

 signals:
  void startRequested();
  void stopRequested();
  void saveRequested(const QString& path);
  void useRequested();

 private:
  QPushButton *start_, *save_, *use_;
  QLabel *status_, *advice_;
  QTableWidget* table_;
  bool active_ = false;
};

}  // namespace waymark::widgets
