#include "widgets/panels/text_panels.hpp"

#include <QFontDatabase>
#include <QPlainTextEdit>
#include <QVBoxLayout>

#include "bridge/session_controller.hpp"

namespace hg {

LogPanel::LogPanel(SessionController& controller, QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  m_text = new QPlainTextEdit(this);
  m_text->setReadOnly(true);
  m_text->setMaximumBlockCount(5000);
  m_text->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  for (const QString& line : controller.messages()) m_text->appendPlainText(line);
  layout->addWidget(m_text);
  connect(&controller, &SessionController::messageLogged, m_text,
          [this](int, const QString& line) { m_text->appendPlainText(line); });
}

QString LogPanel::text() const { return m_text->toPlainText(); }

}  // namespace hg
