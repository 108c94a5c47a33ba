#include "dialogs/shortcut_sheet.h"

#include <QAction>
#include <QHeaderView>
#include <QKeySequence>
#include <QLabel>
#include <QStringList>
#include <QTableWidget>
#include <QVBoxLayout>

namespace digihead {

ShortcutSheet::ShortcutSheet(QWidget* parent) : QDialog(parent) {
  setObjectName("shortcutSheet");
  setWindowTitle(tr("Keyboard Shortcuts"));
  m_table = new QTableWidget(0, 3, this);
  m_table->setObjectName("shortcutTable");
  m_table->setHorizontalHeaderLabels({tr("Keys"), tr("Action"), tr("Where")});
  m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_table->setSelectionMode(QAbstractItemView::NoSelection);
  m_table->verticalHeader()->hide();
  m_table->horizontalHeader()->setStretchLastSection(true);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(m_table);
  layout->addWidget(new QLabel(tr("Mouse: wheel zooms about the cursor, middle-drag or Alt+drag pans, "
                                  "Ctrl+wheel changes the brush size."),
                               this));
  resize(620, 640);
}

void ShortcutSheet::fill(const QList<QAction*>& actions, const QList<QAction*>& movementTab,
                         const QList<QAction*>& regionsTab) {
  m_table->setRowCount(0);
  for (QAction* x : actions) {
    if (x->shortcuts().isEmpty()) continue;
    QStringList keys;
    for (const QKeySequence& k : x->shortcuts()) keys << k.toString(QKeySequence::NativeText);
    const QString where = movementTab.contains(x)  ? tr("Movement tab")
                          : regionsTab.contains(x) ? tr("Regions tab")
                                                   : tr("Everywhere");
    const int row = m_table->rowCount();
    m_table->insertRow(row);
    m_table->setItem(row, 0, new QTableWidgetItem(keys.join(", ")));
    auto* name = new QTableWidgetItem(QString(x->text()).remove('&'));
    name->setToolTip(x->statusTip());
    m_table->setItem(row, 1, name);
    m_table->setItem(row, 2, new QTableWidgetItem(where));
  }
  m_table->resizeColumnsToContents();
}

}  // namespace digihead
