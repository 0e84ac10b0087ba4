// The interface language: the app starts in German when the locale says so (ctest runs this
// with LANG=de_DE.UTF-8), the setting and --language override the locale, and — walking every
// widget, action and menu of the main window in German — no user-visible text is left in
// English: each one is a German translation from translations/handguide_de.ts (a string that
// does not go through tr() cannot be), or data (names, numbers, paths).
#include <QAbstractButton>
#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QGroupBox>
#include <QLabel>
#include <QLibraryInfo>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QRegularExpression>
#include <QSettings>
#include <QSpinBox>
#include <QTabBar>
#include <QTest>
#include <QToolButton>
#include <QTreeWidget>
#include <QXmlStreamReader>
#include <memory>

#include "bridge/headset_server_adapter.hpp"
#include "bridge/resource_paths.hpp"
#include "tests/bridge/bridge_test_support.hpp"
#include "widgets/language.hpp"
#include "widgets/main_window.hpp"
#include "widgets/panels/registration_panel.hpp"
#include "widgets/panels/registration_results.hpp"

using namespace hg;

namespace {

/// Every German translation in the .ts as a pattern (%1, %n, %L1 match any text; mnemonic
/// ampersands dropped, as tool buttons show them).
std::vector<QRegularExpression> germanPatterns(const QString& ts_file) {
  QFile file(ts_file);
  if (!file.open(QIODevice::ReadOnly)) qFatal("cannot read %s", qPrintable(ts_file));
  const QString ts = QString::fromUtf8(file.readAll());
  static const QRegularExpression entry(
      R"(<translation>([^<]+)</translation>|<numerusform>([^<]*)</numerusform>)");
  static const QRegularExpression placeholder(R"(%L?[0-9n])");
  std::vector<QRegularExpression> patterns;
  for (auto it = entry.globalMatch(ts); it.hasNext();) {
    const auto m = it.next();
    QString text = m.captured(1).isEmpty() ? m.captured(2) : m.captured(1);
    text.replace("&lt;", "<").replace("&gt;", ">").replace("&apos;", "'").replace("&quot;", "\"");
    text.replace("&amp;", "&").remove('&');
    if (text.trimmed().isEmpty()) continue;
    QStringList pieces;
    for (const QString& piece : text.split(placeholder))
      pieces << QRegularExpression::escape(piece);
    patterns.emplace_back("^" + pieces.join("(?:.|\\n)*") + "$");
    if (!patterns.back().isValid()) qFatal("bad pattern from '%s'", qPrintable(text));
  }
  return patterns;
}

/// Text that is data, not language: no letters, a path or URL, a name from the model, numbers
/// with units, the language names (each in its own language).
bool isData(const QString& text, const QStringList& names) {
  static const QRegularExpression letters("[A-Za-zÄÖÜäöüß]{2,}");
  if (!text.contains(letters)) return true;
  if (text.contains('/') || text.startsWith("ws://") || text.startsWith("http")) return true;
  static const QStringList fixed = {"HandGuide", "English", "Deutsch", "OpenGL"};
  if (fixed.contains(text)) return true;
  for (const QString& name : names)
    if (text == name) return true;
  // A unit after a number: " mm", " m/s", " °", " fps".
  static const QRegularExpression unit(R"(^\s*(mm|m|m/s|s|rad|deg|°|fps|ms|µs|Hz|%)\s*$)");
  return unit.match(text).hasMatch();
}

}  // namespace

class LanguageTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() { test::isolateSettings(); }

  void theLocaleChoosesGermanAndTheSettingOverridesIt() {
    QSettings().remove("ui/language");
    QCOMPARE(qgetenv("LANG"), QByteArray("de_DE.UTF-8"));
    QCOMPARE(interfaceLocale().language(), QLocale::German);
    QSettings().setValue("ui/language", "en");
    QCOMPARE(interfaceLocale().language(), QLocale::English);
    QCOMPARE(interfaceLocale("de").language(), QLocale::German);  // handguide --language de
    QSettings().remove("ui/language");
  }

  void theAppStartsInGermanWithNoEnglishLeft() {
    // What handguide's main() does at start.
    QVERIFY(installTranslators(*QCoreApplication::instance(), interfaceLocale()));
    SessionController controller;
    QVERIFY(startSession(controller, {}).error.empty());
    MainWindowOptions options;
    options.use_settings = false;
    MainWindow window(controller, options);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTest::qWait(200);

    QStringList menus;
    for (QAction* a : window.menuBar()->actions()) menus << a->text();
    QCOMPARE(menus.first(), QString("&Datei"));
    QVERIFY2(menus.contains("&Ansicht"), qPrintable(menus.join(", ")));
    QVERIFY2(window.stopAction()->text() != "&Stop All Motion", "the Stop action is in English");

    const auto patterns = germanPatterns(HG_TS_FILE);
    QVERIFY(patterns.size() > 250);
    QStringList names;
    const Session& session = *controller.session();
    for (const auto& n : session.robot().kinematics().joint_names)
      names << QString::fromStdString(n);
    for (const auto& l : session.robot().model().links) names << QString::fromStdString(l.name);
    names << QString::fromStdString(session.robot().model().name)
          << QCoreApplication::applicationName();
    QStringList english;
    auto check = [&](const QString& text, const QString& where) {
      const QString t = QString(text).remove('&').trimmed();
      if (t.isEmpty() || isData(t, names)) return;
      for (const QRegularExpression& p : patterns)
        if (p.match(t).hasMatch()) return;
      english << where + ": \"" + t + "\"";
    };
    // A toolbar action's tooltip is its text with its shortcut as Qt writes it ("Modell öffnen
    // (Strg+Umschalt+M)"): the text is checked as the action's.
    auto namesItsShortcut = [](const QAction* a, const QString& tip) {
      const QString key = a->shortcut().toString(QKeySequence::NativeText);
      return !key.isEmpty() &&
             tip == QString(a->text()).remove('&').remove(QStringLiteral("…")) + " (" + key + ")";
    };
    for (QWidget* w : window.findChildren<QWidget*>()) {
      const QString where = w->metaObject()->className();
      auto* tool = qobject_cast<QToolButton*>(w);
      if (!tool || !tool->defaultAction() || !namesItsShortcut(tool->defaultAction(), w->toolTip()))
        check(w->toolTip(), where + " tooltip");
      if (auto* l = qobject_cast<QLabel*>(w)) check(l->text(), where);
      if (auto* b = qobject_cast<QAbstractButton*>(w)) check(b->text(), where);
      if (auto* g = qobject_cast<QGroupBox*>(w)) check(g->title(), where);
      if (auto* d = qobject_cast<QDockWidget*>(w)) check(d->windowTitle(), where);
      if (auto* m = qobject_cast<QMenu*>(w)) check(m->title(), where);
      if (auto* e = qobject_cast<QLineEdit*>(w)) check(e->placeholderText(), where);
      if (auto* s = qobject_cast<QSpinBox*>(w)) check(s->suffix(), where + " suffix");
      if (auto* s = qobject_cast<QDoubleSpinBox*>(w)) check(s->suffix(), where + " suffix");
      if (auto* c = qobject_cast<QComboBox*>(w))
        for (int i = 0; i < c->count(); ++i) check(c->itemText(i), where + " item");
      if (auto* t = qobject_cast<QTabBar*>(w))
        for (int i = 0; i < t->count(); ++i) check(t->tabText(i), where + " tab");
      if (auto* t = qobject_cast<QTreeWidget*>(w))
        for (int i = 0; i < t->columnCount(); ++i)
          check(t->headerItem()->text(i), where + " header");
    }
    for (QAction* a : window.findChildren<QAction*>()) {
      check(a->text(), "QAction");
      if (a->toolTip() != QString(a->text()).remove('&').remove(QStringLiteral("…")) &&
          !namesItsShortcut(a, a->toolTip()))
        check(a->toolTip(), "QAction tooltip");
    }
    // Log lines: "hh:mm:ss " and the translated level ("Fehler: ", "Warnung: ") before the text.
    const QString error_prefix = SessionController::tr("error: ");
    const QString warning_prefix = SessionController::tr("warning: ");
    QCOMPARE(error_prefix, QString("Fehler: "));
    for (QString line : controller.messages()) {
      line.remove(QRegularExpression("^[0-9]{2}:[0-9]{2}:[0-9]{2} "));
      if (line.startsWith(error_prefix)) line.remove(0, error_prefix.size());
      if (line.startsWith(warning_prefix)) line.remove(0, warning_prefix.size());
      check(line, "log");
    }
    QVERIFY2(english.isEmpty(), qPrintable("untranslated:\n  " + english.join("\n  ")));
  }

  void qtsOwnTranslationIsInstalledWhenItsFileExists() {
    // installTranslators() ran above (German); Qt's qtbase_de.qm comes with qt6-translations-l10n.
    const QString expected =
        QLibraryInfo::path(QLibraryInfo::TranslationsPath) + QStringLiteral("/qtbase_de.qm");
    const QString found = qtTranslationsFile(QLocale(QLocale::German));
    if (!QFile::exists(expected)) {
      QVERIFY2(found.isEmpty(), qPrintable(found));
      QSKIP("no qtbase_de.qm: install qt6-translations-l10n (packaging/install-deps)");
    }
    QCOMPARE(QFileInfo(found).canonicalFilePath(), QFileInfo(expected).canonicalFilePath());
    // Installed: Qt's own words are German, in shortcuts and in its dialogs' buttons.
    QCOMPARE(QKeySequence(Qt::CTRL | Qt::Key_S).toString(QKeySequence::NativeText),
             QString("Strg+S"));
    QCOMPARE(QCoreApplication::translate("QPlatformTheme", "Cancel"), QString("Abbrechen"));
  }

  void numbersHaveTheGermanDecimalComma() {
    // installTranslators() made German the default locale: a result shows "7,73 mm" as the spin
    // boxes show "677,6 mm", never "7.73".
    QCOMPARE(QLocale().language(), QLocale::German);
    RegistrationResult r;
    r.rms_mm = 7.734;
    r.fitness = 0.297;
    r.overlap = 0.41;
    r.explained = 0.93;
    r.ambiguity = 0.2;
    r.total_ms = 1234.0;
    r.iterations = 41;
    r.residual_history_mm = {5.2, 5.1};
    RegistrationSettings settings;
    settings.min_fitness = 0.3;
    r.gate = qualityGate(r, settings);
    QCOMPARE(r.gate.failed, std::string("fitness"));
    RegistrationResults results;
    results.show(r, settings);
    QCOMPARE(results.metric("rms"), QString("7,73 mm"));
    QCOMPARE(results.metric("fitness"), QString("0,297"));
    QVERIFY2(results.metric("gate").contains("0,297") && results.metric("gate").contains("0,300"),
             qPrintable(results.metric("gate")));
    QCOMPARE(results.metric("advice"), QString("nicht nötig"));
    r.side_coverage = {.front = 0.4, .back = 0.45, .left = 0.1, .right = 0.8};
    r.advice = secondViewAdvice(r.side_coverage);
    results.show(r, settings);
    QCOMPARE(results.metric("advice"),
             QString("der Scan zeigt nur die rechte Seite des Roboters: scannen Sie ihn auch von "
                     "links"));
    const QString line = RegistrationPanel::summary(r, settings, true);
    QVERIFY2(line.startsWith("RMS 7,7 mm, Fitness 0,30,"), qPrintable(line));
    QVERIFY2(line.contains("1234 ms"), qPrintable(line));  // no group separator, as spin boxes
    QVERIFY2(!line.contains('.'), qPrintable(line));
  }
};

QTEST_MAIN(LanguageTest)
#include "language_test.moc"
