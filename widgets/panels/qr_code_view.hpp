#pragma once
/// Shows a text as a QR code (core/headset/pairing_qr.hpp) with its 4-module quiet zone, black
/// on white whatever the style, scaled to whole pixels per module.

#include <QString>
#include <QWidget>

#include "core/headset/pairing_qr.hpp"

namespace hg {

class QrCodeView : public QWidget {
  Q_OBJECT

 public:
  explicit QrCodeView(QWidget* parent = nullptr);

  /// Encodes `text` (empty: shows nothing); false with `error` when it cannot be encoded.
  bool setText(const QString& text, std::string* error = nullptr);
  const QString& text() const { return m_text; }
  const headset::QrBitmap& bitmap() const { return m_bitmap; }
  /// The code as drawn: 1 pixel per module, quiet zone included.
  QImage image() const;

  QSize sizeHint() const override;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString m_text;
  headset::QrBitmap m_bitmap;
};

}  // namespace hg
