#include "gui/state_banner.h"

#include <QLabel>
#include <QVBoxLayout>

namespace waymark::gui {

namespace {

// Each state's colours: red for a stopped robot or a dead link, amber for a console that cannot
// drive, blue for a replay, dark red for recording (background, text).
constexpr const char* kStyle[StateBanner::kStates] = {
    "background:#c0131b; color:white;", "background:#7a0010; color:white;", "background:#e8a400; color:black;",
    "background:#1f4e8c; color:white;", "background:#5a1010; color:white;"};
constexpr const char* kName[StateBanner::kStates] = {"banner_estop", "banner_link_lost", "banner_view_only",
                                                     "banner_replay", "banner_recording"};

}  // namespace

StateBanner::StateBanner(QWidget* parent) : QWidget(parent) {
  setObjectName("state_banner");
  auto* lay = new QVBoxLayout(this);
  lay->setContentsMargins(0, 0, 0, 0);
  lay->setSpacing(1);
  for (int i = 0; i < kStates; ++i) {
    auto* l = new QLabel;
    l->setObjectName(kName[i]);
    l->setTextFormat(Qt::PlainText);
    l->setWordWrap(true);
    l->setStyleSheet(QString("QLabel { %1 font-weight: bold; font-size: 14px; padding: 4px 10px; }").arg(kStyle[i]));
    l->hide();
    lay->addWidget(l);
    lines_[size_t(i)] = l;
  }
}

void StateBanner::set(State state, const QString& text) {
  QLabel* l = lines_[size_t(state)];
  if (l->text() != text) l->setText(text);
  l->setVisible(!text.isEmpty());
}

QString StateBanner::text(State state) const { return lines_[size_t(state)]->text(); }
bool StateBanner::shown(State state) const { return !lines_[size_t(state)]->isHidden(); }

}  // namespace waymark::gui
