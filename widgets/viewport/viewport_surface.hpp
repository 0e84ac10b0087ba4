#pragma once
/// The native OpenGL window the 3D view draws into, embedded in ViewportWidget with
/// QWidget::createWindowContainer. Its frames swap straight to the window: a QOpenGLWidget's are
/// drawn into a framebuffer object that Qt then composes with the rest of the window, which on a
/// software renderer cost more than drawing them (tests/bench/RESULTS.md, "Desktop app
/// rendering"). Mouse, wheel, enter and leave events go on to the view. The view's GL resources
/// are freed in the context that made them before the native window goes (releaseGl()): when
/// the app's window closes, its native window takes this one with it before the view is deleted.

#include <QWindow>
#include <memory>

class QOpenGLContext;

namespace hg {

class ViewportWidget;

class ViewportSurface : public QWindow {
 public:
  ViewportSurface(ViewportWidget& view, const QSurfaceFormat& format);
  ~ViewportSurface() override;

  /// The context the view's renderer lives in; null before the first makeCurrent().
  QOpenGLContext* context() const { return m_context.get(); }
  /// Makes the context current on this window, creating it on first use; false without a
  /// native window (not shown yet) or when no context could be made.
  bool makeCurrent();
  void doneCurrent();
  /// Draws a frame and swaps it to the window at once; false when the window is not exposed.
  bool renderNow();
  /// Frees the view's GL resources (ViewportWidget::releaseGl) with the context current, once;
  /// the next makeCurrent() initialises them again.
  void releaseGl();

 protected:
  bool event(QEvent* event) override;
  void exposeEvent(QExposeEvent* event) override;

 private:
  ViewportWidget& m_view;
  std::unique_ptr<QOpenGLContext> m_context;
  bool m_context_failed = false, m_gl_ready = false;
};

}  // namespace hg
