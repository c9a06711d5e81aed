// The C-surface law (cell::control, installed) on a synthetic wrench: the part pushes on a
// wall whose normal is +x while the goal is down (-z). Equations 1-7: the velocity has a
// normal part that regulates |F| to F_d and a tangential part towards the goal.
#include <cell/control/c_surface.hpp>

#include <cmath>
#include <cstdio>

int main() {
  cell::control::CSurfaceParameters p;
  p.speed = 0.005;
  p.force = 5.0;
  cell::control::CSurfaceLaw law(3, 0, p);
  cell::control::CPart force(3), torque(0), goal(3), angular_goal(0);
  force << 8.0, 0.0, 0.0;  // pushed back by the wall along +x, 3 N over F_d
  goal << 0.0, 0.0, -1.0;
  const auto& out = law.step(force, torque, goal, angular_goal);
  std::printf("contact %d normal (%.3f %.3f %.3f) velocity (%.6f %.6f %.6f) m/s\n", out.contact ? 1 : 0, out.normal[0],
              out.normal[1], out.normal[2], out.velocity[0], out.velocity[1], out.velocity[2]);
  const double speed = out.velocity.norm();
  // in contact, N along the force, too much force: move away along N (+x), slide towards the goal (-z), at V_d
  const bool ok = out.contact && std::abs(out.normal[0] - 1.0) < 1e-9 && out.velocity[0] > 0.0 &&
                  out.velocity[2] < 0.0 && std::abs(speed - p.speed) < 1e-9;
  std::printf("%s\n", ok ? "ok" : "unexpected output of the C-surface law");
  return ok ? 0 : 1;
}
