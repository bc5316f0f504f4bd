// The decoded-data panel: the text of each decoded symbol with control characters escaped, its
// version, EC level, mask, corrected codewords and orientation, the per-stage times of the frame,
// a history of distinct reads, and copy to clipboard.
#pragma once

#include <string>

#include <QWidget>

#include "vision/qr_pipeline.h"

class QLabel;
class QListWidget;
class QPlainTextEdit;

namespace waymark::widgets {

/// Text for display: control characters as \n, \t, \xNN; invalid UTF-8 as \xNN; at most
/// `max_chars` characters (then "…").
std::string escapeForDisplay(const std::string& text, size_t max_chars = 4096);

class DecodedPanel : public QWidget {
  Q_OBJECT
 public:
  explicit DecodedPanel(QWidget* parent = nullptr);
  void setTrace(const vision::PipelineTrace& trace, double pipeline_ms);
  QString shownText() const;
  int historySize() const;
  void copyToClipboard() const;

 private:
  QPlainTextEdit* text_;
  QLabel* details_;
  QLabel* times_;
  QListWidget* history_;
  std::string last_;
};

}  // namespace waymark::widgets
