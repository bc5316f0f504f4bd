// The mission panel: start the wall-target mission with either controller, abort, pause and step
// it one control cycle at a time, and watch its state, what the code said and its history.
#pragma once

#include <QStringList>
#include <QWidget>

class QComboBox;
class QLabel;
class QListWidget;
class QCheckBox;

namespace waymark::widgets {

struct MissionDisplay {
  QString state = "IDLE";
  bool active = false, failed = false, done = false;
  QString controller, reason, read_text, action;
  double time_to_align_s = -1, last_v = 0, last_w = 0;
  QStringList history;  // "t  STATE: what"
};

class MissionPanel : public QWidget {
  Q_OBJECT
 public:
  explicit MissionPanel(QWidget* parent = nullptr);
  void setDisplay(const MissionDisplay& d);
  QString stateText() const;
  int historySize() const;

 signals:
  void startRequested(int controller);  // 0 paper, 1 proportional
  void abortRequested();
  void pauseRequested(bool paused);
  void stepRequested();

 private:
  QComboBox* controller_;
  QCheckBox* pause_;
  QLabel* state_;
  QLabel* details_;
  QListWidget* history_;
};

}  // namespace waymark::widgets
