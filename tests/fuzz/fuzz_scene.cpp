// Fuzz target: scene text -> parseScene. Any input may be refused with dal::Error; nothing
// else may escape (other exceptions, sanitizer reports, crashes). A scene that parses must
// survive the documented round trip parseScene(sceneToJson(s)) == s, and a few simulation
// steps of it must keep q finite (the controller commands zero velocity on non-finite input).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/io/scene_io.h"
#include "core/sim/simulation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > dal::kMaxSceneBytes) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  dal::Scene scene;
  try {
    scene = dal::parseScene(text, "fuzz/scene.json").scene;
  } catch (const dal::Error&) {
    return 0;  // refused with a message: fine
  }
  // Round trip (scene_io.h: "parseScene(sceneToJson(s)) == s for every scene that came
  // from parseScene").
  dal::Scene again;
  try {
    again = dal::parseScene(dal::sceneToJson(scene), "fuzz/scene.json").scene;
  } catch (const dal::Error& e) {
    std::fprintf(stderr, "round trip refused its own output: %s\n", e.what());
    std::abort();
  }
  if (!(again == scene)) {
    std::fprintf(stderr, "round trip changed the scene\n");
    std::abort();
  }
  // A few steps of the simulation: keeps the input's numbers flowing through the
  // controller and the Box2D world.
  try {
    dal::Simulation sim(scene);
    for (int k = 0; k < 5; ++k) {
      sim.step();
      for (int i = 0; i < sim.q().size(); ++i)
        if (!std::isfinite(sim.q()(i))) {
          std::fprintf(stderr, "non-finite q after step %d\n", k + 1);
          std::abort();
        }
    }
  } catch (const dal::Error&) {
    // Simulation re-validates; refusing is allowed.
  }
  return 0;
}
