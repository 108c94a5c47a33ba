#pragma once

#include <QObject>

class QAction;
class QUndoGroup;

namespace digihead {

/// Every action of the workbench, created in one place with its standard
/// shortcut and a stable objectName (so shortcuts can be overridden and
/// saved, and tests can find them). The main window adds them to menus and
/// wires them; all are window-wide shortcuts.
class WorkbenchActions : public QObject {
  Q_OBJECT
 public:
  WorkbenchActions(QUndoGroup* undoGroup, QObject* parent);

  // File
  QAction* openDrive;
  QAction* recordDrive;
  QAction* exportLabels;  ///< File ▸ Export Labels… (COCO, CVAT, VOC, Cityscapes, labelme)
  QAction* importLabels;  ///< File ▸ Import Labels… (CamVid, Cityscapes, CVAT, VOC, COCO, labelme)
  QAction* saveMask;
  QAction* quit;
  // Edit
  QAction* undo;
  QAction* redo;
  // Navigate
  QAction* nextFrame;
  QAction* previousFrame;
  QAction* forward10;
  QAction* back10;
  QAction* forward100;
  QAction* back100;
  QAction* firstFrame;
  QAction* lastFrame;
  QAction* nextAnnotated;
  QAction* previousAnnotated;
  // View
  QAction* showMovementPane;
  QAction* showRegionsPane;
  QAction* showGridsPane;
  QAction* showEvaluatePane;
  QAction* resetZoom;
  // Movement pane
  QAction* deleteDot;
  QAction* acceptSuggestion;
  QAction* showBands;
  // Crayon pane
  QAction* toolSafe;
  QAction* toolUnsafe;
  QAction* toolEraser;
  QAction* fillClosedStrokes;
  QAction* hideOverlay;
  QAction* brushSmaller;
  QAction* brushLarger;
  QAction* copyPreviousMask;
  QAction* carryMask;
  QAction* propagateMask;
  QAction* startFromGrid;
  QAction* classifierAssist;   ///< checkable: retrain the appearance classifier as the user paints
  QAction* acceptPrediction;   ///< the classifier's prediction into the unpainted pixels
  // Review (issue 25's loop)
  QAction* annotateDrive;     ///< auto-annotate every frame into DRIVE/auto (background job)
  QAction* showAutoLayer;     ///< checkable: the auto mask under the painting where no hand mask exists
  QAction* nextDoubtful;      ///< the next frame of the review queue (most doubtful first)
  QAction* previousDoubtful;
  QAction* acceptAutoMask;    ///< the auto mask becomes the frame's hand mask (saved, undoable)
  QAction* learnFromCorrections;  ///< checkable: a saved correction rebuilds the grids and re-annotates
  // Guidance and jobs
  QAction* nextDue;
  QAction* detectMovement;
  QAction* cancelJobs;
  // Help
  QAction* shortcutSheet;  ///< every shortcut, generated from the actions themselves
  QAction* about;

  QList<QAction*> all() const;
  QList<QAction*> movementActions() const;
  QList<QAction*> crayonActions() const;

 private:
  QAction* make(const char* objectName, const QString& text, const QKeySequence& key, const QString& icon = {});
  QList<QAction*> m_all;
};

}  // namespace digihead
