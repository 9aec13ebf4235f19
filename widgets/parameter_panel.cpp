#include "widgets/parameter_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>

#include "core/io/scene_io.h"
#include "core/io/scene_source.h"

namespace dal {

namespace {
QString qs(const std::string& s) { return QString::fromStdString(s); }

/// What an edit at `path` touches: the run restarts for arms, bases, the object and the
/// sim block (the initial grasp and the step define the run); the rest is a live edit.
Document::Changes changeOf(const std::string& path) {
  auto starts = [&](const char* p) { return path.rfind(p, 0) == 0; };
  if (starts("tasks")) return path.find(".path") != std::string::npos ? Document::Changes(Document::Tasks | Document::PathShape)
                                                                     : Document::Changes(Document::Tasks);
  if (starts("controller")) return Document::Controller;
  if (starts("faults")) return Document::Faults;
  if (starts("obstacles")) return Document::Obstacles;
  return Document::Arms;
}
}  // namespace

ParameterPanel::ParameterPanel(Document* doc, QWidget* parent) : QWidget(parent), doc_(doc) {
  auto* v = new QVBoxLayout(this);
  v->setContentsMargins(2, 2, 2, 2);
  filter_ = new QLineEdit(this);
  filter_->setObjectName("parameterFilter");
  filter_->setPlaceholderText(tr("Filter, e.g. gain, threshold, tasks[2]"));
  filter_->setClearButtonEnabled(true);
  v->addWidget(filter_);
  table_ = new QTableWidget(0, 4, this);
  table_->setObjectName("parameterTable");
  table_->setHorizontalHeaderLabels({tr("Parameter"), tr("Value"), tr("Unit"), tr("Accepted")});
  table_->verticalHeader()->hide();
  // Every column as wide as its longest text, a vector value too (a stretched Value column
  // got what the others left, 94 px, and cut a joint vector): the table scrolls sideways to
  // the range column (issue 24.3).
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  // Titles at the left of their columns: a centred "Value" sat in the part of its 500 px
  // column scrolled away.
  table_->horizontalHeader()->setDefaultAlignment(Qt::AlignLeft | Qt::AlignVCenter);
  table_->setHorizontalScrollMode(QAbstractItemView::ScrollPerPixel);
  table_->setToolTip(tr("Every value of the scene; double-click a value to change it (one undo step, as --set does)"));
  v->addWidget(table_, 1);
  message_ = new QLabel(this);
  message_->setObjectName("parameterMessage");
  message_->setWordWrap(true);
  v->addWidget(message_);

  connect(filter_, &QLineEdit::textChanged, this, [this](const QString& f) {
    for (int r = 0; r < table_->rowCount(); ++r)
      table_->setRowHidden(r, !f.isEmpty() && !table_->item(r, 0)->text().contains(f, Qt::CaseInsensitive) &&
                                  !table_->item(r, 0)->toolTip().contains(f, Qt::CaseInsensitive));
  });
  connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* it) {
    if (building_ || it->column() != 1) return;
    const QString path = table_->item(it->row(), 0)->text();
    if (!setValue(path, it->text().trimmed())) {
      // Back to the scene's value: nothing changed.
      building_ = true;
      it->setText(it->data(Qt::UserRole).toString());
      building_ = false;
    }
  });
  connect(doc_, &Document::changed, this, [this] { rebuild(); });
  rebuild();
}

void ParameterPanel::rebuild() {
  building_ = true;
  std::vector<SceneParameter> ps = sceneParameters(doc_->scene());
  // What one tunes first, first: tasks, controller, faults, sim; the geometry last.
  auto rank = [](const std::string& path) {
    static const char* kOrder[] = {"tasks", "controller", "faults", "sim", "obstacles", "object", "master", "arms"};
    for (int k = 0; k < 8; ++k)
      if (path.rfind(kOrder[k], 0) == 0) return k;
    return 8;
  };
  std::stable_sort(ps.begin(), ps.end(),
                   [&](const SceneParameter& a, const SceneParameter& b) { return rank(a.path) < rank(b.path); });
  table_->setRowCount(static_cast<int>(ps.size()));
  for (int r = 0; r < static_cast<int>(ps.size()); ++r) {
    const SceneParameter& p = ps[r];
    const QString tip = qs(p.meaning.empty() ? p.path : p.path + ": " + p.meaning) +
                        (p.range.empty() ? QString() : tr("\nAccepted: %1").arg(qs(p.range)));
    auto* name = new QTableWidgetItem(qs(p.path));
    name->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    name->setToolTip(tip);
    auto* value = new QTableWidgetItem(qs(p.value));
    value->setData(Qt::UserRole, qs(p.value));
    value->setToolTip(tip);
    auto* unit = new QTableWidgetItem(qs(p.unit));
    unit->setFlags(Qt::ItemIsEnabled);
    auto* range = new QTableWidgetItem(qs(p.range));
    range->setFlags(Qt::ItemIsEnabled);
    range->setToolTip(tip);
    table_->setItem(r, 0, name);
    table_->setItem(r, 1, value);
    table_->setItem(r, 2, unit);
    table_->setItem(r, 3, range);
  }
  building_ = false;
  if (!filter_->text().isEmpty()) emit filter_->textChanged(filter_->text());
}

int ParameterPanel::rowOf(const QString& path) const {
  for (int r = 0; r < table_->rowCount(); ++r)
    if (table_->item(r, 0)->text() == path) return r;
  return -1;
}

QString ParameterPanel::message() const { return message_->text(); }

bool ParameterPanel::setValue(const QString& path, const QString& value, QString* error) {
  try {
    SceneSource src = sceneSource(doc_->scene(), doc_->scene().name);
    const std::string p = path.toStdString();
    applyOverride(src.json, p, value.toStdString(), "set");
    const LoadResult r = parseSceneJson(src.json, doc_->scene().name);
    if (r.scene == doc_->scene()) return true;  // the same value: no undo step
    message_->setText(tr("%1 = %2").arg(path, value));
    message_->setStyleSheet("");
    doc_->edit(r.scene, changeOf(p), tr("Set %1 = %2").arg(path, value));
    return true;
  } catch (const std::exception& e) {
    QString why = qs(e.what());
    // The reader's message starts with the scene's name; the path is what matters here.
    const QString prefix = qs(doc_->scene().name) + ": ";
    if (why.startsWith(prefix)) why = why.mid(prefix.size());
    message_->setText(tr("Refused: %1").arg(why));
    message_->setStyleSheet("color: #b00020;");
    if (error) *error = why;
    return false;
  }
}

}  // namespace dal
