// "Put the glass down": a planner asks Domus where, takes the best surface, prints the plan.
//   put_glass CLOUD [MAP]   (CLOUD seen from the robot at the map origin: x forward, y left, z up [m];
//                            MAP a world map journal, created if missing, kept between runs)
#include <domus/kb.hpp>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) try {
  using domus::kb::Value;
  using domus::kb::Var;
  if (argc < 2 || argc > 3) return std::fprintf(stderr, "usage: put_glass CLOUD [MAP]\n"), 2;
  domus::kb::Options options;
  options.libraries = domus::kb::kWorldMap;  // the world map and its queries (place_for/3, ...)
  if (argc == 3) options.map_file = argv[2];
  domus::kb::KnowledgeBase kb(options);
  kb.perceive(argv[1]);  // the robot's pose map <- base: identity
  // Where can the glass go? Answers come best first.
  const auto places = kb.ask("place_for", {Value::atom("glass"), Var{"S"}, Var{"P"}});
  if (places.empty()) return std::puts("no place for the glass"), 1;
  const auto& best = places.front();
  const auto p = best["P"].as_point();
  const double d = std::hypot(p.x, p.y), standoff = 0.6;  // [m] robot base to the spot
  const double k = d > standoff ? 1 - standoff / d : 0, yaw = std::atan2(p.y, p.x);
  std::printf("plan: put the glass on %s (best of %zu surfaces)\n", best["S"].as_atom().c_str(), places.size());
  std::printf("  1. move_to  base (%.3f, %.3f) yaw %.3f rad\n", k * p.x, k * p.y, yaw);
  std::printf("  2. place    glass at (%.3f, %.3f, %.3f)\n", p.x, p.y, p.z);
  std::printf("  3. release  gripper\n");
  return 0;
} catch (const domus::kb::PrologError& e) {
  std::fprintf(stderr, "put_glass: %s\n", e.what());
  return 1;
}
