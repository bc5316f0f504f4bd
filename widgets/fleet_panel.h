// The fleet panel (waymark --fleet): every VDA 5050 vehicle on the broker, a row each (its
// link, what it does, its order, battery, errors), the picked one's errors and actions below;
// buttons that ask for its pause, resume and cancel, a pause of them all, and an order through
// points clicked on the map. It draws what it is given and asks; the window sends.
#pragma once

#include <QString>
#include <QWidget>
#include <utility>
#include <vector>

#include "fleet/vda_fleet.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace waymark::widgets {

class FleetPanel : public QWidget {
  Q_OBJECT
 public:
  explicit FleetPanel(QWidget* parent = nullptr);
  /// The vehicles (in their colours' order), the steady time now, the broker's link.
  void setVehicles(const std::vector<fleet::FleetVehicle>& vehicles, double now_s, bool broker_up,
                   const QString& url);
  /// The picked vehicle's key ("" when none).
  QString picked() const;
  /// Map clicks add the order's points while this is on.
  bool orderByClicks() const;
  /// The points clicked so far (map frame, m).
  void setDraft(const std::vector<std::pair<double, double>>& points);
  int rows() const;
  QString cell(int row, int column) const;

 signals:
  void actionRequested(const QString& key, const QString& action_type);
  void pauseAllRequested();
  void sendOrderRequested(const QString& key);
  void clearDraftRequested();

 private:
  QLabel* broker_;
  QTableWidget* table_;
  QLabel* details_;
  QPushButton *pause_, *resume_, *cancel_, *pause_all_, *by_clicks_, *send_, *clear_;
  QLabel* draft_;
  std::vector<QString> keys_;
  bool have_draft_ = false;
};

}  // namespace waymark::widgets
