// "Put the glass down": a planner asks Domus where, takes the best surface, prints the plan.
//   put_glass CLOUD.pcd          (base frame: x forward, y left, z up; metres)
#include <domus/kb.hpp>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) try {
  if (argc != 2) return std::fprintf(stderr, "usage: put_glass CLOUD\n"), 2;
  domus::kb::KnowledgeBase kb;
  // Where can the glass go? Until the world map's place_for/3 (ranked best first) is merged this
  // asks for the horizontal planes of one frame at table heights; swap in the next line for it.
  const std::string where = "domus_load_cloud(" + domus::kb::quoted(argv[1]) + ", C), domus_extract(C, Cs, []), "
      "member(component(S, horizontal, Ps), Cs), memberchk(center(P), Ps), P = point(_, _, Z), Z > 0.6, Z < 1.2";
  // const std::string where = "place_for(glass, S, P)";
  const auto best = kb.once(where);
  if (!best) return std::puts("no place for the glass"), 1;
  const auto p = (*best)["P"].as_point();
  const double d = std::hypot(p.x, p.y), standoff = 0.6;  // [m] robot base to the spot
  const double ax = p.x * (1 - standoff / d), ay = p.y * (1 - standoff / d), yaw = std::atan2(p.y, p.x);
  std::printf("plan: put the glass on %s\n", (*best)["S"].to_text().c_str());
  std::printf("  1. move_to  base (%.3f, %.3f) yaw %.3f rad\n", ax, ay, yaw);
  std::printf("  2. place    glass at (%.3f, %.3f, %.3f)\n", p.x, p.y, p.z);
  std::printf("  3. release  gripper\n");
  return 0;
} catch (const domus::kb::PrologError& e) {
  std::fprintf(stderr, "put_glass: %s\n", e.what());
  return 1;
}
