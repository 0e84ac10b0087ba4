#pragma once
/// A boxed text over the 3D view (its next-step hint, its clearance line). The view's native
/// GL window covers any widget placed over it, so the box is painted into an image when its
/// text changes and drawn as a texture over each frame.

#include <QFont>
#include <QImage>
#include <QPoint>
#include <QSize>
#include <QString>
#include <memory>

class QOpenGLTexture;
class QOpenGLTextureBlitter;

namespace hg {

class TextBox {
 public:
  /// Text wrapped at `max_width` widget pixels (0: one line per paragraph).
  explicit TextBox(int max_width = 0);
  ~TextBox();

  /// Sets the text (empty: no box) in `font`; repaints the box's image only when either changed.
  void setText(const QString& text, const QFont& font);
  const QString& text() const { return m_text; }
  /// The box with its padding, in widget pixels; empty without text.
  QSize size() const { return m_size; }
  /// The box as drawn at `dpr` device pixels per widget pixel (transparent around its corners).
  QImage image(qreal dpr) const;

  /// Draws the box with its top left corner at `at` (widget pixels) into the bound framebuffer,
  /// `viewport_px` device pixels large. With the context current; `blitter` created in it.
  void draw(QOpenGLTextureBlitter& blitter, QPoint at, QSize viewport_px, qreal dpr);
  /// Frees the texture; with the context it was made in current.
  void releaseGl();

  static constexpr int kPadding = 6;  ///< widget pixels between the box's edge and its text

 private:
  int m_max_width;
  QString m_text;
  QFont m_font;
  QSize m_size;
  std::unique_ptr<QOpenGLTexture> m_texture;
  qreal m_texture_dpr = 0.0;  ///< the texture's scale; 0: stale
};

}  // namespace hg
