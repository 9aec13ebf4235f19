#include "widgets/panels.h"

#include <QDesktopServices>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>
#include <QTextDocumentFragment>
#include <QUrl>

#include "core/io/claims.h"
#include "core/io/data_dirs.h"
#include "core/io/exercise.h"
#include "core/io/scene_io.h"

// The Lesson dock: the preset's lesson (resources/lessons), its claims filled in from the
// run, and its links to times, scenes and sweeps.

namespace dal {

// ---------------------------------------------------------------- LessonPanel
LessonPanel::LessonPanel(Document* doc, QWidget* parent) : QTextBrowser(parent), doc_(doc) {
  setOpenExternalLinks(true);
  // The lesson's comparisons open compare mode with one click (compare:N links).
  setOpenLinks(false);
  connect(this, &QTextBrowser::anchorClicked, this, [this](const QUrl& u) {
    if (u.scheme() == "compare") emit compareRequested(u.path().toInt());
    else if (u.scheme() == "sweep") emit sweepRequested(u.path().toInt());
    else if (u.scheme() == "scene") emit sceneRequested(u.path());
    else if (u.scheme() == "time") emit timeRequested(u.path().toDouble());
    else if (u.scheme() == "http" || u.scheme() == "https") QDesktopServices::openUrl(u);
  });
  setToolTip(tr("What this scene shows, the equations behind it, and what to try"));
  connect(doc_, &Document::changed, this, [this](Document::Changes w) {
    if (w == Document::Everything) load();
  });
  load();
}

QString LessonPanel::lessonsDir() { return QString::fromStdString(dal::lessonsDir()); }

namespace {
/// The lesson's times as time: links: "t = 2.5 s" whole, and the time after at / from /
/// after / until / to ("at 24.27 s", "from about 50 s"). Not inside code spans or links.
QString linkTimes(const QString& md) {
  static const QRegularExpression time(
      "(`[^`]*`|\\[[^\\]]*\\]\\([^)]*\\))"                                     // code span or link: kept
      "|(?<![\\w.])(t = )(\\d+(?:\\.\\d+)?)( s)\\b"                          // t = 2.5 s
      "|\\b((?:at|from|after|until|to) (?:about )?)(\\d+(?:\\.\\d+)?)( s)\\b");  // at 24.27 s
  QString out;
  qsizetype last = 0;
  for (auto it = time.globalMatch(md); it.hasNext();) {
    const QRegularExpressionMatch m = it.next();
    out += md.mid(last, m.capturedStart() - last);
    last = m.capturedEnd();
    if (m.capturedLength(1)) out += m.captured(1);
    else if (m.capturedLength(3))
      out += QString("[%1%2%3](time:%2)").arg(m.captured(2), m.captured(3), m.captured(4));
    else
      out += QString("%1[%2%3](time:%2)").arg(m.captured(5), m.captured(6), m.captured(7));
  }
  return out + md.mid(last);
}
}  // namespace


void LessonPanel::load() {
  const Scene& s = doc_->scene();
  // A lesson named after the scene itself, else the scene's lesson id (shared by variants).
  const QString file = QString::fromStdString(lessonPath(s));
  // The scene's own comparisons, each a link that runs it beside this one (issue 15).
  QString compare;
  if (!s.comparisons.empty()) {
    compare = "\n\n## " + tr("Compare") + "\n\n" +
              tr("Run a variant of this scene beside it, in lockstep (Simulation > Compare with):") + "\n";
    for (size_t i = 0; i < s.comparisons.size(); ++i) {
      const Comparison& k = s.comparisons[i];
      if (const std::string why = comparisonProblem(s, k); !why.empty()) {  // kept, cannot run
        compare += QString("\n- %1 (%2): ").arg(QString::fromStdString(k.label), QString::fromStdString(overridesLabel(k.set))) +
                   tr("cannot run on this scene: %1").arg(QString::fromStdString(why));
        continue;
      }
      compare += QString("\n- [%1](compare:%2) (%3)")
                     .arg(QString::fromStdString(k.label))
                     .arg(i)
                     .arg(QString::fromStdString(overridesLabel(k.set)));
    }
  }
  // The scene's suggested sweeps (issue 23): one click runs one in Simulation > Sweep.
  if (!s.sweeps.empty()) {
    compare += "\n\n## " + tr("Sweep") + "\n\n" +
               tr("Run the scene for every listed value, in parallel, and plot the result (Simulation > Sweep):") +
               "\n";
    for (size_t i = 0; i < s.sweeps.size(); ++i) {
      QStringList vary;
      for (const SweepAxis& a : s.sweeps[i].axes) vary << QString::fromStdString(a.path);
      compare += QString("\n- [%1](sweep:%2) (%3 against %4)")
                     .arg(QString::fromStdString(s.sweeps[i].label))
                     .arg(i)
                     .arg(QString::fromStdString(s.sweeps[i].metric), vary.join(tr(" and ")));
    }
  }
  QFile f(file);
  if (!file.isEmpty() && f.open(QIODevice::ReadOnly)) {
    // Checked claims ({{metric = value}}, core/io/claims.h) read as their numbers.
    // Exercise blocks (core/io/exercise.h) read as their label, task and goal.
    QString text = QString::fromStdString(showExercises(showClaims(f.readAll().toStdString())));
    // A preset the lesson names in italics (*obstacle_wheelchair_no_obstacle*) is a link that
    // opens it (after the unsaved-edits question).
    static const QRegularExpression named("\\*([a-z0-9_]+)\\*");
    for (auto it = named.globalMatch(text); it.hasNext();) {
      const QString name = it.next().captured(1);
      if (QFileInfo::exists(QString::fromStdString(scenesDir()) + "/" + name + ".json"))
        text.replace("*" + name + "*", QString("*[%1](scene:%1)*").arg(name));
    }
    if (file.endsWith(".md")) setMarkdown(linkTimes(text) + compare);
    else setHtml(text + (compare.isEmpty() ? QString() : QTextDocumentFragment::fromMarkdown(compare).toHtml()));
    return;
  }
  // No lesson file: show what the scene says about itself.
  QString md = "# " + QString::fromStdString(s.title.empty() ? s.name : s.title) + "\n\n" +
               QString::fromStdString(showClaims(s.description)) + "\n";
  for (const std::string& n : s.notes) md += "\n- " + QString::fromStdString(showClaims(n));
  setMarkdown(linkTimes(md) + compare);
}

}  // namespace dal
