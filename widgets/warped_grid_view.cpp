#include "warped_grid_view.h"

#include <QPainter>

#include "qr/codewords.h"
#include "qr/version.h"
#include "qt_image.h"

namespace waymark::widgets {

WarpedGridView::WarpedGridView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(150, 150);
}

void WarpedGridView::setCode(const vision::CodeTrace* code) {
  const qr::BitMatrix old_bits = bits_;
  const std::vector<uint8_t> old_corrected = corrected_;
  const QString old_caption = caption_;
  rectified_.release();
  bits_ = qr::BitMatrix(0);
  dim_ = version_ = corrected_modules_ = 0;
  decoded_ = false;
  corrected_.clear();
  caption_.clear();
  if (code && code->sampling.bits.dim() >= 21) {
    rectified_ = code->correction.rectified;
    bits_ = code->sampling.bits;
    dim_ = bits_.dim();
    version_ = (dim_ - 17) / 4;
    decoded_ = static_cast<bool>(code->decode.status);
    function_ = qr::functionPatternMap(version_);
    corrected_.assign(static_cast<size_t>(dim_) * dim_, 0);
    // Codeword k occupies data modules 8k … 8k+7 in placement order.
    std::vector<char> hit;
    for (int k : code->decode.corrected_positions) {
      if (k < 0) continue;
      if (static_cast<size_t>(k) >= hit.size()) hit.resize(k + 1, 0);
      hit[k] = 1;
    }
    const bool mirrored = code->decode.mirrored;
    int index = 0;
    qr::forEachDataModule(function_, [&](int x, int y) {
      const int cw = index++ / 8;
      if (cw < static_cast<int>(hit.size()) && hit[cw]) {
        const int mx = mirrored ? y : x, my = mirrored ? x : y;
        corrected_[static_cast<size_t>(my) * dim_ + mx] = 1;
        ++corrected_modules_;
      }
    });
    caption_ =
        tr("%1×%1 (v%2) — %3 — %4 codewords corrected")
            .arg(dim_)
            .arg(version_)
            .arg(decoded_ ? tr("decoded") : QString::fromStdString(code->decode.status.message()))
            .arg(code->decode.corrected_positions.size());
  }
  if (!(bits_ == old_bits) || corrected_ != old_corrected || caption_ != old_caption)
    overlay_ = QImage();
  update();
}

namespace {
constexpr int kCaptionH = 20;

/// Where the symbol lies in a widget of `size`: its top-left module's corner and one module, px.
/// The rectified view has one module of margin around the symbol.
void symbolPlace(const QSize& size, int dim, QPointF& origin, double& module) {
  const double total = std::min(size.width(), size.height() - kCaptionH) - 8;
  module = total / (dim + 2);
  origin = QPointF((size.width() - total) / 2 + module, 4 + module);
}
}  // namespace

void WarpedGridView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(40, 40, 44));
  if (dim_ == 0) {
    p.setPen(Qt::lightGray);
    p.drawText(rect(), Qt::AlignCenter, tr("no code sampled yet"));
    return;
  }
  QPointF o;
  double m = 0;
  symbolPlace(size(), dim_, o, m);
  const double side = m * dim_;
  if (!rectified_.empty())
    p.drawImage(QRectF(o - QPointF(m, m), QSizeF(side + 2 * m, side + 2 * m)),
                toQImage(rectified_));
  else
    p.fillRect(QRectF(o, QSizeF(side, side)), Qt::white);
  if (overlay_.size() != size()) drawOverlay();
  p.drawImage(0, 0, overlay_);
}

void WarpedGridView::drawOverlay() {
  overlay_ = QImage(size(), QImage::Format_ARGB32_Premultiplied);
  overlay_.fill(Qt::transparent);
  QPainter p(&overlay_);
  QPointF o;
  double m = 0;
  symbolPlace(size(), dim_, o, m);
  const double side = m * dim_;
  // Function patterns tinted, timing rows marked.
  for (int y = 0; y < dim_; ++y)
    for (int x = 0; x < dim_; ++x) {
      const QRectF cell(o.x() + x * m, o.y() + y * m, m, m);
      const bool timing = (x == 6 && y >= 8 && y < dim_ - 8) || (y == 6 && x >= 8 && x < dim_ - 8);
      if (timing)
        p.fillRect(cell, QColor(170, 60, 255, 90));
      else if (function_.get(x, y))
        p.fillRect(cell, QColor(60, 140, 255, 60));
    }
  // Sampled bits: a dot per module, dark or light as read.
  p.setRenderHint(QPainter::Antialiasing);
  const double r = std::max(1.0, m * 0.22);
  for (int y = 0; y < dim_; ++y)
    for (int x = 0; x < dim_; ++x) {
      const QPointF c(o.x() + (x + 0.5) * m, o.y() + (y + 0.5) * m);
      const bool dark = bits_.get(x, y);
      p.setPen(QPen(dark ? QColor(255, 255, 255, 180) : QColor(0, 0, 0, 180), 0.8));
      p.setBrush(dark ? QColor(0, 0, 0) : QColor(255, 255, 255));
      p.drawEllipse(c, r, r);
    }
  // Corrected codewords.
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(QColor(255, 30, 30), std::max(1.0, m * 0.15)));
  for (int y = 0; y < dim_; ++y)
    for (int x = 0; x < dim_; ++x)
      if (corrected_[static_cast<size_t>(y) * dim_ + x])
        p.drawRect(QRectF(o.x() + x * m + 1, o.y() + y * m + 1, m - 2, m - 2));
  // Grid lines.
  p.setRenderHint(QPainter::Antialiasing, false);
  p.setPen(QPen(QColor(0, 200, 120, 110), 1));
  for (int i = 0; i <= dim_; ++i) {
    p.drawLine(QPointF(o.x() + i * m, o.y()), QPointF(o.x() + i * m, o.y() + side));
    p.drawLine(QPointF(o.x(), o.y() + i * m), QPointF(o.x() + side, o.y() + i * m));
  }
  p.setPen(decoded_ ? QColor(120, 230, 120) : QColor(240, 160, 80));
  p.drawText(QRectF(0, height() - kCaptionH, width(), kCaptionH), Qt::AlignCenter, caption_);
}

}  // namespace waymark::widgets
