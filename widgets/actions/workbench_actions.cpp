#include "actions/workbench_actions.h"

#include <QAction>
#include <QActionGroup>
#include <QIcon>
#include <QUndoGroup>

namespace digihead {

QAction* WorkbenchActions::make(const char* objectName, const QString& text, const QKeySequence& key, const QString& icon) {
  auto* a = new QAction(text, this);
  a->setObjectName(QString::fromLatin1(objectName));
  if (!key.isEmpty()) {
    a->setShortcut(key);
    a->setToolTip(QStringLiteral("%1 (%2)").arg(QString(text).remove('&'), key.toString(QKeySequence::NativeText)));
  }
  if (!icon.isEmpty()) a->setIcon(QIcon(icon));
  m_all.push_back(a);
  return a;
}

WorkbenchActions::WorkbenchActions(QUndoGroup* undoGroup, QObject* parent) : QObject(parent) {
  openDrive = make("actionOpenDrive", tr("&Open Drive…"), QKeySequence::Open, ":/icons/open.svg");
  recordDrive = make("actionRecordDrive", tr("&Record Drive…"), Qt::CTRL | Qt::Key_R);
  recordDrive->setStatusTip(tr("Record a new drive from a camera and an accelerometer"));
  exportLabels = make("actionExportLabels", tr("&Export Labels…"), QKeySequence());
  exportLabels->setStatusTip(tr("Region masks as COCO, CVAT masks, Pascal VOC, Cityscapes or labelme labels"));
  importLabels = make("actionImportLabels", tr("&Import Labels…"), QKeySequence());
  importLabels->setStatusTip(tr("CamVid, Cityscapes, CVAT, Pascal VOC, COCO or labelme labels as this drive's region masks"));
  saveMask = make("actionSaveMask", tr("&Save Region Mask"), QKeySequence::Save, ":/icons/save.svg");
  quit = make("actionQuit", tr("&Quit"), QKeySequence::Quit);

  undo = undoGroup->createUndoAction(this, tr("&Undo"));
  undo->setObjectName("actionUndo");
  undo->setShortcut(QKeySequence::Undo);
  undo->setIcon(QIcon(":/icons/undo.svg"));
  redo = undoGroup->createRedoAction(this, tr("&Redo"));
  redo->setObjectName("actionRedo");
  redo->setShortcuts(QKeySequence::Redo);
  redo->setIcon(QIcon(":/icons/redo.svg"));
  m_all << undo << redo;

  nextFrame = make("actionNextFrame", tr("Next Frame"), Qt::Key_Right);
  previousFrame = make("actionPreviousFrame", tr("Previous Frame"), Qt::Key_Left);
  forward10 = make("actionForward10", tr("Forward 10 Frames"), Qt::SHIFT | Qt::Key_Right);
  back10 = make("actionBack10", tr("Back 10 Frames"), Qt::SHIFT | Qt::Key_Left);
  forward100 = make("actionForward100", tr("Forward 100 Frames"), Qt::Key_PageDown);
  back100 = make("actionBack100", tr("Back 100 Frames"), Qt::Key_PageUp);
  firstFrame = make("actionFirstFrame", tr("First Frame"), Qt::Key_Home);
  lastFrame = make("actionLastFrame", tr("Last Frame"), Qt::Key_End);
  nextAnnotated = make("actionNextAnnotated", tr("Next Annotated Frame"), Qt::CTRL | Qt::Key_Right);
  previousAnnotated = make("actionPreviousAnnotated", tr("Previous Annotated Frame"), Qt::CTRL | Qt::Key_Left);

  showMovementPane = make("actionShowMovementPane", tr("&Movement Dots"), Qt::CTRL | Qt::Key_1);
  showRegionsPane = make("actionShowRegionsPane", tr("&Regions (Crayon)"), Qt::CTRL | Qt::Key_2);
  showGridsPane = make("actionShowGridsPane", tr("&Grids"), Qt::CTRL | Qt::Key_3);
  showEvaluatePane = make("actionShowEvaluatePane", tr("&Evaluate"), Qt::CTRL | Qt::Key_4);
  resetZoom = make("actionResetZoom", tr("Reset &Zoom"), Qt::CTRL | Qt::Key_0);

  deleteDot = make("actionDeleteDot", tr("Delete Dot"), QKeySequence::Delete);
  acceptSuggestion = make("actionAcceptSuggestion", tr("Accept Suggestion and Move On"), Qt::Key_A, ":/icons/accept.svg");
  showBands = make("actionShowBands", tr("Show Class &Bands"), Qt::Key_B);
  showBands->setCheckable(true);
  showBands->setChecked(true);

  toolSafe = make("actionToolSafe", tr("Safe"), Qt::Key_1, ":/icons/safe.svg");
  toolUnsafe = make("actionToolUnsafe", tr("Unsafe"), Qt::Key_2, ":/icons/unsafe.svg");
  toolEraser = make("actionToolEraser", tr("Eraser"), Qt::Key_E, ":/icons/eraser.svg");
  auto* tools = new QActionGroup(this);
  for (QAction* a : {toolSafe, toolUnsafe, toolEraser}) {
    a->setCheckable(true);
    tools->addAction(a);
  }
  toolSafe->setChecked(true);
  fillClosedStrokes = make("actionFillClosedStrokes", tr("Fill"), Qt::Key_F, ":/icons/fill.svg");
  fillClosedStrokes->setCheckable(true);
  fillClosedStrokes->setStatusTip(tr("Close each stroke and fill its inside"));
  hideOverlay = make("actionHideOverlay", tr("Hide Overlay"), Qt::Key_H, ":/icons/hide.svg");
  hideOverlay->setIconText(tr("Hide"));  // short toolbar labels: every tool fits at 1024 px
  hideOverlay->setCheckable(true);
  brushSmaller = make("actionBrushSmaller", tr("Smaller Brush"), Qt::Key_BracketLeft);
  brushLarger = make("actionBrushLarger", tr("Larger Brush"), Qt::Key_BracketRight);
  copyPreviousMask = make("actionCopyPreviousMask", tr("Copy Previous Mask"), Qt::Key_P, ":/icons/copy.svg");
  copyPreviousMask->setIconText(tr("Copy"));
  carryMask = make("actionCarryMask", tr("Carry Previous Mask (Shifted by Movement)"), Qt::Key_C);
  carryMask->setIconText(tr("Carry"));
  carryMask->setStatusTip(tr("The nearest earlier mask, shifted sideways by the detected movement since its frame"));
  propagateMask = make("actionPropagateMask", tr("&Propagate…"), Qt::CTRL | Qt::SHIFT | Qt::Key_P);
  propagateMask->setStatusTip(tr("Carry this frame's mask over the next N frames by the detected movement, saved as "
                                 "their masks (stops at a frame that has one; a background job)"));
  startFromGrid = make("actionStartFromGrid", tr("Start From Grid Suggestion"), Qt::Key_G);
  startFromGrid->setIconText(tr("From Grid"));
  startFromGrid->setStatusTip(tr("Replace the mask with the grid of this frame's movement class (Grids tab)"));

  classifierAssist = make("actionClassifierAssist", tr("Classifier Assist"), Qt::Key_I);
  classifierAssist->setCheckable(true);
  classifierAssist->setIconText(tr("Assist"));
  classifierAssist->setStatusTip(tr("Retrain an appearance classifier from what is painted and show its prediction"));
  acceptPrediction = make("actionAcceptPrediction", tr("Accept Classifier Prediction"), Qt::SHIFT | Qt::Key_I);
  acceptPrediction->setIconText(tr("Accept"));
  acceptPrediction->setStatusTip(tr("Fill the unpainted pixels with the classifier's prediction (one undo step)"));

  annotateDrive = make("actionAnnotateDrive", tr("&Annotate Drive…"), Qt::CTRL | Qt::SHIFT | Qt::Key_A);
  annotateDrive->setStatusTip(tr("Auto-annotate every frame into the drive's auto/ folder (grids or classifier; "
                                 "hand masks are never touched)"));
  showAutoLayer = make("actionShowAutoLayer", tr("Show &Auto Layer"), Qt::Key_L);
  showAutoLayer->setCheckable(true);
  showAutoLayer->setChecked(true);
  showAutoLayer->setIconText(tr("Auto"));
  showAutoLayer->setStatusTip(tr("Show the auto mask (teal safe, amber unsafe, stronger = surer) where no hand mask exists"));
  nextDoubtful = make("actionNextDoubtful", tr("&Next Doubtful Frame"), Qt::Key_D);
  nextDoubtful->setStatusTip(tr("The next frame of the review queue: the frames the tool doubts most come first"));
  previousDoubtful = make("actionPreviousDoubtful", tr("&Previous Doubtful Frame"), Qt::SHIFT | Qt::Key_D);
  acceptAutoMask = make("actionAcceptAutoMask", tr("A&ccept Auto Mask"), Qt::SHIFT | Qt::Key_A, ":/icons/accept.svg");
  acceptAutoMask->setIconText(tr("Accept Auto"));
  acceptAutoMask->setStatusTip(tr("Make this frame's auto mask its hand mask and save it (one undo step)"));

  learnFromCorrections = make("actionLearnFromCorrections", tr("&Learn From Corrections"), {});
  learnFromCorrections->setCheckable(true);
  learnFromCorrections->setChecked(true);
  learnFromCorrections->setStatusTip(tr("After Annotate Drive, each saved correction or accept rebuilds the grids "
                                        "(or retrains the classifier) and re-annotates the drive in the background"));

  nextDue = make("actionNextDue", tr("Next Frame &Due"), Qt::Key_N);
  nextDue->setStatusTip(tr("The next frame the thesis's sampling asks for (every 100th; every 10th while turning)"));
  detectMovement = make("actionDetectMovement", tr("&Detect Movement"), Qt::CTRL | Qt::Key_D);
  detectMovement->setStatusTip(tr("Run the movement detector over the whole drive (background job)"));
  cancelJobs = make("actionCancelJobs", tr("&Cancel Jobs"), Qt::Key_Escape, ":/icons/cancel.svg");

  shortcutSheet = make("actionShortcutSheet", tr("&Keyboard Shortcuts"), QKeySequence::HelpContents);
  shortcutSheet->setStatusTip(tr("Every key of the workbench, read from its actions"));
  about = make("actionAbout", tr("&About DigiHead Workbench"), {});
  about->setMenuRole(QAction::AboutRole);
}

QList<QAction*> WorkbenchActions::all() const { return m_all; }

QList<QAction*> WorkbenchActions::movementActions() const { return {deleteDot, acceptSuggestion, showBands}; }

QList<QAction*> WorkbenchActions::crayonActions() const {
  return {toolSafe,    toolUnsafe,       toolEraser, fillClosedStrokes, hideOverlay, brushSmaller,
          brushLarger, copyPreviousMask, carryMask,  propagateMask,     startFromGrid, classifierAssist, acceptPrediction, saveMask,
          acceptAutoMask};
}

}  // namespace digihead
