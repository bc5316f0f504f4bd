#include "gui/state_banner.h"

#include <QHBoxLayout>
#include <QLabel>

namespace waymark::gui {

namespace {

// Each state's colours: red for a stopped robot or a dead link, amber for a console that cannot
// drive, blue for a replay, dark red for recording (background, text).
constexpr const char* kStyle[StateBanner::kStates] = {
    "background:#c0131b; color:white;", "background:#7a0010; color:white;",
    "background:#e8a400; color:black;", "background:#1f4e8c; color:white;",
    "background:#5a1010; color:white;"};
constexpr const char* kName[StateBanner::kStates] = {
    "banner_estop", "banner_link_lost", "banner_view_only", "banner_replay", "banner_recording"};

}  // namespace

StateBanner::StateBanner(QWidget* parent) : QWidget(parent) {
  setObjectName("state_banner");
  auto* lay = new QHBoxLayout(this);
  lay->setContentsMargins(0, 0, 0, 0);
  lay->setSpacing(2);
  auto label = [&](const QString& name, const char* style) {
    auto* l = new QLabel;
    l->setObjectName(name);
    l->setTextFormat(Qt::PlainText);
    // However long its text, a segment never widens the window: it shares the strip.
    l->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    l->setStyleSheet(
        QString("QLabel { %1 font-weight: bold; font-size: 14px; padding: 3px 10px; }").arg(style));
    lay->addWidget(l, 1);
    return l;
  };
  for (int i = 0; i < kStates; ++i) {
    lines_[size_t(i)] = label(kName[i], kStyle[i]);
    lines_[size_t(i)]->hide();
  }
  calm_ = label("banner_armed", "background:#d8d8d8; color:#404040;");
  calm_->setText(tr("no alarm — Space, Esc or the red E-STOP stops every robot"));
  setFixedHeight(calm_->sizeHint().height());
}

void StateBanner::showCalm() {
  bool any = false;
  for (QLabel* l : lines_) any = any || !l->isHidden();
  calm_->setVisible(!any);
}

void StateBanner::set(State state, const QString& text) {
  QLabel* l = lines_[size_t(state)];
  if (l->text() != text) {
    l->setText(text);
    l->setToolTip(text);  // the whole text, where the strip cuts it
  }
  l->setVisible(!text.isEmpty());
  showCalm();
}

QString StateBanner::text(State state) const {
  return lines_[size_t(state)]->text();
}
bool StateBanner::shown(State state) const {
  return !lines_[size_t(state)]->isHidden();
}

}  // namespace waymark::gui
