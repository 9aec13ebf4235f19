// Headless --exercise (issue 26 point 3): a lecturer grades a student's saved scene against
// one exercise of its lesson. The verdict is core's evaluateExercise on the finished run, the
// same function the Exercises dock calls on the run it shows.
#include <cstdio>

#include "app/headless_cli.h"
#include "core/io/atomic_file.h"
#include "core/model/types.h"
#include "core/io/exercise.h"

namespace dal::cli {

int runExercise(const Options& o) {
  if (!o.out.empty()) ensureDir(o.out, "--out");
  // The exercise is found once the scene is built (its lesson is the scene's), before the
  // run: a wrong number or label stops here.
  std::vector<Exercise> list;
  std::string lesson;
  int i = -1;
  Progress progress(!o.quiet, 0);
  RunListener l = listen(o, progress);
  l.loaded = [&, warn = l.loaded](const LoadResult& lr) {
    if (warn) warn(lr);
    const Scene& sc = lr.scene;
    list = loadExercises(sc);
    lesson = lessonPath(sc);
    if (list.empty())
      throw Error("--exercise: scene " + sc.name + " has no exercises (" +
                  (lesson.empty() ? "no lesson file for it" : "none in " + lesson) + ")");
    i = findExercise(list, o.exercise);
    if (i < 0) {
      std::string known;
      for (size_t k = 0; k < list.size(); ++k)
        known += (k ? ", " : "") + std::to_string(k + 1) + " \"" + list[k].label + "\"";
      throw Error("--exercise " + o.exercise + ": no such exercise in " + lesson + " (it has " + known + ")");
    }
  };
  const SceneRun run = runSceneFile(o.scene, setOverrides(o), l);
  progress.done();
  const Scene& sc = run.loaded.scene;
  const Exercise& e = list[i];
  const ExerciseResult r = evaluateExercise(e, sc, run.sim->samples(), run.sim->metrics(), true);
  if (!o.out.empty()) writeFileAtomic(o.out + "/trajectory.csv", trajectoryCsv(sc, run.sim->samples()));

  std::printf("exercise %d \"%s\" of %s\n", i + 1, e.label.c_str(), lesson.c_str());
  std::printf("scene: %s (%s)\n", sc.name.c_str(), o.scene.c_str());
  std::printf("goal: %s\n", e.goal_text.c_str());
  for (const ClauseResult& c : r.clauses) std::printf("  %s\n", c.line().c_str());
  if (!r.score_line.empty()) std::printf("%s\n", r.score_line.c_str());
  std::printf("verdict: %s\n", r.headline().c_str());
  return r.state == ExerciseState::Reached ? 0 : 1;
}

}  // namespace dal::cli
