#include "widgets/viewport/text_box.hpp"

#include <QFontMetrics>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QOpenGLTexture>
#include <QOpenGLTextureBlitter>
#include <QPainter>
#include <cmath>

namespace hg {
namespace {

const QColor kBoxColor(20, 22, 26, 170);
const QColor kTextColor(0xe8, 0xea, 0xed);
constexpr int kTextFlags = Qt::AlignLeft | Qt::AlignTop | Qt::TextWordWrap;

}  // namespace

TextBox::TextBox(int max_width) : m_max_width(max_width) {}

TextBox::~TextBox() = default;

void TextBox::setText(const QString& text, const QFont& font) {
  if (text == m_text && font == m_font) return;
  m_text = text;
  m_font = font;
  m_texture_dpr = 0.0;
  if (m_text.isEmpty()) {
    m_size = {};
    return;
  }
  const QFontMetrics metrics(m_font);
  const int wrap = m_max_width > 0 ? m_max_width - 2 * kPadding : 1 << 20;
  const QRect text_rect = metrics.boundingRect(QRect(0, 0, wrap, 1 << 20), kTextFlags, m_text);
  m_size = text_rect.size() + QSize(2 * kPadding, 2 * kPadding);
}

QImage TextBox::image(qreal dpr) const {
  if (m_size.isEmpty()) return {};
  QImage image(QSize(static_cast<int>(std::ceil(m_size.width() * dpr)),
                     static_cast<int>(std::ceil(m_size.height() * dpr))),
               QImage::Format_ARGB32_Premultiplied);
  image.setDevicePixelRatio(dpr);
  image.fill(Qt::transparent);
  QPainter painter(&image);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setPen(Qt::NoPen);
  painter.setBrush(kBoxColor);
  painter.drawRoundedRect(QRectF(QPointF(0, 0), QSizeF(m_size)), 4.0, 4.0);
  painter.setPen(kTextColor);
  painter.setFont(m_font);
  painter.drawText(QRect(QPoint(0, 0), m_size).adjusted(kPadding, kPadding, -kPadding, -kPadding),
                   kTextFlags, m_text);
  return image;
}

void TextBox::draw(QOpenGLTextureBlitter& blitter, QPoint at, QSize viewport_px, qreal dpr) {
  if (m_size.isEmpty()) return;
  if (!m_texture || m_texture_dpr != dpr) {
    m_texture = std::make_unique<QOpenGLTexture>(image(dpr), QOpenGLTexture::DontGenerateMipMaps);
    m_texture->setMinMagFilters(QOpenGLTexture::Nearest, QOpenGLTexture::Nearest);
    m_texture_dpr = dpr;
  }
  const QRectF target(QPointF(at) * dpr, QSizeF(m_texture->width(), m_texture->height()));
  QOpenGLFunctions* gl = QOpenGLContext::currentContext()->functions();
  gl->glDisable(GL_DEPTH_TEST);
  gl->glEnable(GL_BLEND);
  gl->glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  blitter.bind();
  blitter.blit(m_texture->textureId(),
               QOpenGLTextureBlitter::targetTransform(target, QRect(QPoint(0, 0), viewport_px)),
               QOpenGLTextureBlitter::OriginTopLeft);
  blitter.release();
  gl->glDisable(GL_BLEND);
}

void TextBox::releaseGl() {
  m_texture.reset();
  m_texture_dpr = 0.0;
}

}  // namespace hg
