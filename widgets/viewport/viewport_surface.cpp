#include "widgets/viewport/viewport_surface.hpp"

#include <QCoreApplication>
#include <QOpenGLContext>
#include <QPlatformSurfaceEvent>

#include "widgets/viewport/viewport_widget.hpp"

namespace hg {

ViewportSurface::ViewportSurface(ViewportWidget& view, const QSurfaceFormat& format)
    : m_view(view) {
  setSurfaceType(QSurface::OpenGLSurface);
  setFormat(format);
}

ViewportSurface::~ViewportSurface() = default;

bool ViewportSurface::makeCurrent() {
  if (!handle() || m_context_failed) return false;
  if (!m_context) {
    m_context = std::make_unique<QOpenGLContext>();
    m_context->setFormat(requestedFormat());
    if (!m_context->create()) {
      m_context_failed = true;
      m_context.reset();
      m_view.reportGlUnavailable(QCoreApplication::translate(
          "hg::ViewportSurface", "no OpenGL context could be made for the 3D view"));
      return false;
    }
  }
  if (!m_context->makeCurrent(this)) return false;
  if (!m_gl_ready) {
    m_gl_ready = true;
    m_view.initializeGl();
  }
  return true;
}

void ViewportSurface::doneCurrent() {
  if (m_context) m_context->doneCurrent();
}

bool ViewportSurface::renderNow() {
  if (!isExposed() || !makeCurrent()) return false;
  m_view.drawFrame(m_context->defaultFramebufferObject(), size(), devicePixelRatio());
  m_context->swapBuffers(this);
  return true;
}

void ViewportSurface::releaseGl() {
  if (!m_gl_ready) return;
  m_gl_ready = false;
  if (!handle() || !m_context || !m_context->makeCurrent(this)) return;
  m_view.releaseGl();
  m_context->doneCurrent();
}

bool ViewportSurface::event(QEvent* event) {
  switch (event->type()) {
    case QEvent::UpdateRequest:
      renderNow();
      return true;
    case QEvent::PlatformSurface:
      // The native window is about to go (its own or a parent's destroy()): the context can
      // still be made current on it.
      if (static_cast<QPlatformSurfaceEvent*>(event)->surfaceEventType() ==
          QPlatformSurfaceEvent::SurfaceAboutToBeDestroyed)
        releaseGl();
      return QWindow::event(event);
    // The view handles its input as a widget (and its tests send it there): the window covers
    // it exactly, so the positions hold.
    case QEvent::MouseButtonPress:
    case QEvent::MouseButtonRelease:
    case QEvent::MouseButtonDblClick:
    case QEvent::MouseMove:
    case QEvent::Wheel:
    case QEvent::Enter:
    case QEvent::Leave:
      QCoreApplication::sendEvent(&m_view, event);
      return true;
    default:
      return QWindow::event(event);
  }
}

void ViewportSurface::exposeEvent(QExposeEvent* event) {
  (void)event;
  if (isExposed()) renderNow();
}

}  // namespace hg
