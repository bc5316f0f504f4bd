#include "fleet_panel.h"

#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "map/map_scene.h"

namespace waymark::widgets {

namespace {
/// What a vehicle is doing, in a word or two.
QString activity(const fleet::FleetVehicle& v) {
  if (v.estop != "NONE" && !v.estop.empty())
    return QObject::tr("E-STOP (%1)").arg(QString::fromStdString(v.estop));
  if (v.paused) return QObject::tr("paused");
  if (v.driving) return QObject::tr("driving");
  return v.nodes.empty() ? QObject::tr("idle") : QObject::tr("waiting");
}
}  // namespace

FleetPanel::FleetPanel(QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  broker_ = new QLabel;
  broker_->setWordWrap(true);
  lay->addWidget(broker_);
  table_ = new QTableWidget(0, 5);
  table_->setObjectName("fleetTable");
  table_->setHorizontalHeaderLabels(
      {tr("Vehicle"), tr("Link"), tr("Doing"), tr("Order · last node · left"), tr("Errors")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setMinimumHeight(90);
  lay->addWidget(table_, 1);
  details_ = new QLabel;
  details_->setWordWrap(true);
  details_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  lay->addWidget(details_);
  auto* buttons = new QGridLayout;
  pause_ = new QPushButton(tr("Pause"));
  resume_ = new QPushButton(tr("Resume"));
  cancel_ = new QPushButton(tr("Cancel order"));
  pause_all_ = new QPushButton(tr("Pause every vehicle"));
  pause_->setToolTip(tr("startPause to the picked vehicle: it stands still, its order holds"));
  resume_->setToolTip(tr("stopPause to the picked vehicle: its order goes on"));
  cancel_->setToolTip(tr("cancelOrder to the picked vehicle: it stops where it is"));
  pause_all_->setToolTip(
      tr("startPause to every vehicle on the broker (the E-STOP does this too, after latching "
         "this console's own robots)"));
  buttons->addWidget(pause_, 0, 0);
  buttons->addWidget(resume_, 0, 1);
  buttons->addWidget(cancel_, 0, 2);
  buttons->addWidget(pause_all_, 1, 0, 1, 3);
  by_clicks_ = new QPushButton(tr("Order by clicks"));
  by_clicks_->setCheckable(true);
  by_clicks_->setToolTip(
      tr("While on, a click on the map adds a node (instead of a goal for this console's "
         "robot); Send order sends the picked vehicle from where it stands through them"));
  send_ = new QPushButton(tr("Send order"));
  clear_ = new QPushButton(tr("Clear"));
  buttons->addWidget(by_clicks_, 2, 0);
  buttons->addWidget(send_, 2, 1);
  buttons->addWidget(clear_, 2, 2);
  lay->addLayout(buttons);
  draft_ = new QLabel;
  draft_->setWordWrap(true);
  lay->addWidget(draft_);
  auto ask = [this](const char* type) {
    return [this, type] {
      if (!picked().isEmpty()) emit actionRequested(picked(), QString::fromLatin1(type));
    };
  };
  connect(pause_, &QPushButton::clicked, this, ask("startPause"));
  connect(resume_, &QPushButton::clicked, this, ask("stopPause"));
  connect(cancel_, &QPushButton::clicked, this, ask("cancelOrder"));
  connect(pause_all_, &QPushButton::clicked, this, [this] { emit pauseAllRequested(); });
  connect(send_, &QPushButton::clicked, this, [this] {
    if (!picked().isEmpty()) emit sendOrderRequested(picked());
  });
  connect(clear_, &QPushButton::clicked, this, [this] { emit clearDraftRequested(); });
  setDraft({});
  setVehicles({}, 0, false, QString());
}

QString FleetPanel::picked() const {
  const int r = table_->currentRow();
  return r >= 0 && r < static_cast<int>(keys_.size()) ? keys_[size_t(r)] : QString();
}

bool FleetPanel::orderByClicks() const {
  return by_clicks_->isChecked();
}
int FleetPanel::rows() const {
  return table_->rowCount();
}
QString FleetPanel::cell(int row, int column) const {
  const QTableWidgetItem* it = table_->item(row, column);
  return it ? it->text() : QString();
}

void FleetPanel::setDraft(const std::vector<std::pair<double, double>>& points) {
  have_draft_ = !points.empty();
  QStringList l;
  for (const auto& [x, y] : points) l << QString("(%1, %2)").arg(x, 0, 'f', 2).arg(y, 0, 'f', 2);
  draft_->setText(points.empty() ? tr("Order: no node clicked yet")
                                 : tr("Order: here → %1").arg(l.join(" → ")));
  send_->setEnabled(have_draft_ && !picked().isEmpty());
}

void FleetPanel::setVehicles(const std::vector<fleet::FleetVehicle>& vehicles, double now_s,
                             bool broker_up, const QString& url) {
  broker_->setText(broker_up ? tr("Broker %1: %n vehicle(s)", "", int(vehicles.size())).arg(url)
                             : tr("Broker %1: <b>not connected</b> (trying again)").arg(url));
  const QString keep = picked();
  keys_.clear();
  table_->setRowCount(static_cast<int>(vehicles.size()));
  int row = 0, keep_row = -1;
  for (const fleet::FleetVehicle& v : vehicles) {
    const QString key = QString::fromStdString(v.key());
    keys_.push_back(key);
    if (key == keep) keep_row = row;
    const bool stale = now_s - v.heard_s > 3;
    const QString link = v.connection.empty() ? tr("?") : QString::fromStdString(v.connection);
    size_t left = 0;
    for (const auto& n : v.nodes) left += n.released;
    const QString order =
        v.order_id.empty()
            ? tr("none")
            : QString("%1 · %2 · %3%4")
                  .arg(QString::fromStdString(v.order_id))
                  .arg(QString::fromStdString(v.last_node_id))
                  .arg(left)
                  .arg(v.nodes.size() > left ? tr(" + %1 horizon").arg(v.nodes.size() - left)
                                             : QString());
    const QStringList cells = {
        QString::fromStdString(v.serial),
        stale && v.connection == "ONLINE" ? tr("ONLINE, silent %1 s").arg(int(now_s - v.heard_s))
                                          : link,
        activity(v), order,
        v.errors.empty()
            ? tr("none")
            : QString::fromStdString(v.errors.front()) +
                  (v.errors.size() > 1 ? tr(" (+%1)").arg(v.errors.size() - 1) : QString())};
    const cv::Vec3b c = map::robotColour(v.colour);
    for (int col = 0; col < cells.size(); ++col) {
      auto* it = table_->item(row, col);
      if (!it) table_->setItem(row, col, it = new QTableWidgetItem);
      it->setText(cells[col]);
      it->setForeground(col == 0 ? QColor(c[0], c[1], c[2]) : palette().color(QPalette::Text));
      if (col == 4 && !v.errors.empty()) it->setForeground(QColor(180, 80, 0));
      if (col == 1 && v.connection != "ONLINE") it->setForeground(QColor(190, 0, 0));
    }
    ++row;
  }
  if (keep_row >= 0 && table_->currentRow() != keep_row) table_->selectRow(keep_row);
  if (table_->currentRow() < 0 && !vehicles.empty()) table_->selectRow(0);
  const int r = table_->currentRow();
  if (r >= 0 && r < static_cast<int>(vehicles.size())) {
    const fleet::FleetVehicle& v = vehicles[size_t(r)];
    QStringList lines;
    lines << tr("<b>%1</b> %2 at (%3, %4)%5 · battery %6 · last state %7 ms on the way")
                 .arg(QString::fromStdString(v.key()), QString::fromStdString(v.series))
                 .arg(v.x, 0, 'f', 2)
                 .arg(v.y, 0, 'f', 2)
                 .arg(v.position_initialized ? QString() : tr(", not localized"))
                 .arg(v.battery < 0 ? tr("?") : QString("%1 %").arg(v.battery, 0, 'f', 0))
                 .arg(v.state_latency_ms, 0, 'f', 0);
    for (const std::string& e : v.errors)
      lines << tr("error: %1").arg(QString::fromStdString(e).toHtmlEscaped());
    for (const auto& [a, st] : v.actions)
      lines << QString("%1: %2").arg(QString::fromStdString(a).toHtmlEscaped(),
                                     QString::fromStdString(st));
    details_->setText(lines.join("<br>"));
  } else {
    details_->setText(tr("No vehicle on the broker yet."));
  }
  for (QPushButton* b : {pause_, resume_, cancel_}) b->setEnabled(r >= 0);
  pause_all_->setEnabled(!vehicles.empty());
  send_->setEnabled(have_draft_ && r >= 0);
}

}  // namespace waymark::widgets
