#pragma once
// The views' text read-out, written once so the 2D and 3D overlays say the same thing in the
// same units (mm for errors and distances) and follow the timeline: while scrubbing every
// line is the recorded sample under the cursor; otherwise the live report, with the run's
// state (running, paused, finished at the scene's duration).
#include <QString>
#include <QStringList>

#include "widgets/sim_runner.h"

namespace dal {

/// The recorded sample the timeline shows, or null when live.
const Sample* scrubbedSample(const SimRunner& runner);

/// The rule that raised a joint with its equation: "supervisor (5.17)", "P_IB (5.14)", ...
QString raisedByText(RaisedBy by);

/// "running", "paused", "finished at T = 6 s (Play starts again)", "recorded (scrubbing)".
QString runStateText(const SimRunner& runner);

/// The read-out lines: time and run state, grasp and path error, s, the joints in their
/// threshold zones, the obstacle distance and contacts, degraded flags.
QStringList readoutLines(const Scene& s, const SimRunner& runner);

/// Compare mode: run B's line at the same instant (its grasp and path error, the path
/// error's B - A against A's `path_a`, s, the obstacle distance, degraded flags); empty
/// when not comparing.
QString readoutLineB(const Scene& s, const SimRunner& runner, double path_a);

}  // namespace dal
