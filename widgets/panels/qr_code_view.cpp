#include "widgets/panels/qr_code_view.hpp"

#include <QImage>
#include <QPainter>

namespace hg {
namespace {

constexpr int kQuietZone = 4;  ///< modules of light border the QR standard asks for

}  // namespace

QrCodeView::QrCodeView(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
}

bool QrCodeView::setText(const QString& text, std::string* error) {
  if (text == m_text) return true;
  m_text = text;
  m_bitmap = {};
  bool ok = true;
  if (!text.isEmpty()) {
    try {
      m_bitmap = headset::encodeQr(text.toStdString());
    } catch (const std::exception& e) {
      if (error) *error = e.what();
      ok = false;
    }
  }
  updateGeometry();
  update();
  return ok;
}

QImage QrCodeView::image() const {
  if (m_bitmap.size == 0) return {};
  const int side = m_bitmap.size + 2 * kQuietZone;
  QImage image(side, side, QImage::Format_Grayscale8);
  image.fill(255);
  for (int r = 0; r < m_bitmap.size; ++r)
    for (int c = 0; c < m_bitmap.size; ++c)
      if (m_bitmap.dark(r, c)) image.setPixel(kQuietZone + c, kQuietZone + r, qRgb(0, 0, 0));
  return image;
}

QSize QrCodeView::sizeHint() const {
  const int side = m_bitmap.size ? (m_bitmap.size + 2 * kQuietZone) * 4 : 0;
  return {side, side};
}

void QrCodeView::paintEvent(QPaintEvent*) {
  const QImage code = image();
  if (code.isNull()) return;
  const int scale = std::max(1, std::min(width(), height()) / code.width());
  const int side = code.width() * scale;
  QPainter painter(this);
  painter.drawImage(QRect((width() - side) / 2, 0, side, side), code);
}

}  // namespace hg
