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
  const SceneSource src = readSceneSource(o.scene);
  const LoadResult lr = buildScene(src, o);
  const Scene& sc = lr.scene;
  if (!o.quiet)
    for (const auto& w : lr.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  const std::vector<Exercise> list = loadExercises(sc);
  const std::string lesson = lessonPath(sc);
  if (list.empty())
    throw Error("--exercise: scene " + sc.name + " has no exercises (" +
                (lesson.empty() ? "no lesson file for it" : "none in " + lesson) + ")");
  const int i = findExercise(list, o.exercise);
  if (i < 0) {
    std::string known;
    for (size_t k = 0; k < list.size(); ++k)
      known += (k ? ", " : "") + std::to_string(k + 1) + " \"" + list[k].label + "\"";
    throw Error("--exercise " + o.exercise + ": no such exercise in " + lesson + " (it has " + known + ")");
  }
  const Exercise& e = list[i];
  if (!o.out.empty()) ensureDir(o.out, "--out");

  Simulation sim(sc);
  {
    Progress progress(!o.quiet, sc.duration);
    try {
      sim.run(-1, [&](double t) { progress(t); });
    } catch (const std::exception& ex) {
      throw Error(o.scene + ": run failed at t = " + std::to_string(sim.t()) + " s: " + ex.what());
    }
  }
  const ExerciseResult r = evaluateExercise(e, sc, sim.samples(), sim.metrics(), true);
  if (!o.out.empty()) writeFileAtomic(o.out + "/trajectory.csv", trajectoryCsv(sc, sim.samples()));

  std::printf("exercise %d \"%s\" of %s\n", i + 1, e.label.c_str(), lesson.c_str());
  std::printf("scene: %s (%s)\n", sc.name.c_str(), o.scene.c_str());
  std::printf("goal: %s\n", e.goal_text.c_str());
  for (const ClauseResult& c : r.clauses) std::printf("  %s\n", c.line().c_str());
  if (!r.score_line.empty()) std::printf("%s\n", r.score_line.c_str());
  std::printf("verdict: %s\n", r.headline().c_str());
  return r.state == ExerciseState::Reached ? 0 : 1;
}

}  // namespace dal::cli
