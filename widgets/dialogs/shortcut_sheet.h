#pragma once

#include <QDialog>
#include <QList>

class QAction;
class QTableWidget;

namespace digihead {

/// The Keyboard Shortcuts sheet (Help ▸ F1): every action with a shortcut,
/// its keys and the tab where it works.
class ShortcutSheet : public QDialog {
  Q_OBJECT
 public:
  explicit ShortcutSheet(QWidget* parent = nullptr);

  /// Lists `actions` that have a shortcut; those in `movementTab` / `regionsTab`
  /// work only on that tab, the others everywhere.
  void fill(const QList<QAction*>& actions, const QList<QAction*>& movementTab, const QList<QAction*>& regionsTab);

 private:
  QTableWidget* m_table;
};

}  // namespace digihead
