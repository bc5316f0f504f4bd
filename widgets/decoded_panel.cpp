#include "decoded_panel.h"

#include <cstdio>

#include <QApplication>
#include <QClipboard>
#include <QDateTime>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>

namespace waymark::widgets {

std::string escapeForDisplay(const std::string& s, size_t max_chars) {
  std::string out;
  size_t chars = 0;
  auto hex = [&](unsigned char c) {
    char b[8];
    std::snprintf(b, sizeof b, "\\x%02X", c);
    out += b;
  };
  for (size_t i = 0; i < s.size() && chars < max_chars; ++chars) {
    const unsigned char c = s[i];
    if (c == '\n') {
      out += "\\n";
      ++i;
      continue;
    }
    if (c == '\t') {
      out += "\\t";
      ++i;
      continue;
    }
    if (c == '\r') {
      out += "\\r";
      ++i;
      continue;
    }
    if (c < 0x20 || c == 0x7F) {
      hex(c);
      ++i;
      continue;
    }
    if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    // A whole, valid UTF-8 sequence is kept; anything else is shown byte by byte.
    const int n = (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
    bool ok = n > 0 && i + n <= s.size();
    for (int k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (ok && n == 2 && c < 0xC2) ok = false;  // overlong
    if (!ok) {
      hex(c);
      ++i;
      continue;
    }
    // C1 controls (U+0080–U+009F) are escaped too.
    if (n == 2 && c == 0xC2 && static_cast<unsigned char>(s[i + 1]) < 0xA0) {
      hex(static_cast<unsigned char>(s[i + 1]));
      i += 2;
      continue;
    }
    out.append(s, i, n);
    i += n;
  }
  if (chars >= max_chars && out.size() < s.size()) out += "…";
  return out;
}

DecodedPanel::DecodedPanel(QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  text_ = new QPlainTextEdit;
  text_->setReadOnly(true);
  text_->setMaximumBlockCount(200);
  text_->setPlaceholderText(tr("nothing decoded in this frame"));
  text_->setMinimumHeight(60);
  details_ = new QLabel;
  details_->setWordWrap(true);
  details_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  times_ = new QLabel;
  times_->setWordWrap(true);
  auto* copy = new QPushButton(tr("Copy"));
  copy->setToolTip(tr("Copy the decoded text (unescaped) to the clipboard"));
  connect(copy, &QPushButton::clicked, this, [this] { copyToClipboard(); });
  auto* row = new QHBoxLayout;
  row->addWidget(details_, 1);
  row->addWidget(copy);
  history_ = new QListWidget;
  history_->setMinimumHeight(60);
  lay->addWidget(text_, 2);
  lay->addLayout(row);
  lay->addWidget(times_);
  lay->addWidget(new QLabel(tr("History")));
  lay->addWidget(history_, 1);
}

void DecodedPanel::setTrace(const vision::PipelineTrace& trace, double pipeline_ms) {
  QStringList texts, details;
  std::string joined;
  for (const auto& d : trace.decoded) {
    texts << QString::fromStdString(escapeForDisplay(d.text));
    joined += d.text;
    details << tr("v%1-%2, mask %3, %4 corrected, %5°%6%7")
                   .arg(d.version)
                   .arg(QString::fromStdString(d.ec_level))
                   .arg(d.mask)
                   .arg(d.corrected)
                   .arg(d.orientation_deg, 0, 'f', 1)
                   .arg(d.mirrored ? tr(", mirrored") : QString())
                   .arg(d.corners_extrapolated ? tr(", finder grid") : QString());
  }
  const QString shown = texts.join("\n");
  if (text_->toPlainText() != shown) text_->setPlainText(shown);
  details_->setText(details.isEmpty() ? QString::fromStdString(trace.failure) : details.join("; "));
  vision::StageTimes t;
  for (const auto& p : trace.passes) {
    t.binarize_ms += p.times.binarize_ms;
    t.finder_ms += p.times.finder_ms;
    t.posture_ms += p.times.posture_ms;
    t.edges_ms += p.times.edges_ms;
    t.correction_ms += p.times.correction_ms;
    t.revision_ms += p.times.revision_ms;
    t.sampling_ms += p.times.sampling_ms;
    t.decode_ms += p.times.decode_ms;
  }
  times_->setText(
      tr("binarize %1 · finders %2 · posture %3 · edges %4 · correction %5 · revision %6 · "
         "sampling %7 · decode %8 · pipeline %9 ms (%10 passes) · frame %11 ms")
          .arg(t.binarize_ms, 0, 'f', 2)
          .arg(t.finder_ms, 0, 'f', 2)
          .arg(t.posture_ms, 0, 'f', 2)
          .arg(t.edges_ms, 0, 'f', 2)
          .arg(t.correction_ms, 0, 'f', 2)
          .arg(t.revision_ms, 0, 'f', 2)
          .arg(t.sampling_ms, 0, 'f', 2)
          .arg(t.decode_ms, 0, 'f', 2)
          .arg(trace.total_ms, 0, 'f', 2)
          .arg(trace.passes.size())
          .arg(pipeline_ms, 0, 'f', 2));
  if (!joined.empty() && joined != last_) {
    history_->insertItem(0,
                         QDateTime::currentDateTime().toString("hh:mm:ss.zzz  ") + shown.left(200));
    while (history_->count() > 500) delete history_->takeItem(history_->count() - 1);
  }
  if (!joined.empty()) last_ = joined;
}

QString DecodedPanel::shownText() const {
  return text_->toPlainText();
}
int DecodedPanel::historySize() const {
  return history_->count();
}

void DecodedPanel::copyToClipboard() const {
  QApplication::clipboard()->setText(QString::fromStdString(last_));
}

}  // namespace waymark::widgets
