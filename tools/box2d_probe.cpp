// rolldem-box2d-probe: why rolldem mirrors bodies instead of letting Box2D own them.
// Measures, on the panel's scales, (1) the overlap error of float32 positions, (2) a b2World
// body that cannot move at DEM time steps because its float position does not change, and
// (3) a b2World body falling asleep. Prints one line per finding (docs/design.md quotes them).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <box2d/box2d.h>

#include "hex_lattice.h"

using namespace rolldem;

int main() {
  // (1) Overlaps of the S.G. lattice pre-compressed to u = 2 r eps, from float positions.
  for (double eps : {1e-3, 1e-4, 1e-5}) {
    Simulation sim;
    HexLatticeDef def;
    def.compression = eps;
    add_hex_lattice(sim, def);
    const Grains& g = sim.grains;
    double worst = 0.0, sum_sq = 0.0;
    int count = 0;
    for (std::size_t i = 0; i + 1 < g.size(); ++i) {
      const std::size_t j = i + 1;  // the next grain up the same column (or the next column)
      const double d = std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]);
      const double u = 2.0 * def.r - d;
      if (u <= 0.0) continue;
      const float dxf = static_cast<float>(g.x[i]) - static_cast<float>(g.x[j]);
      const float dyf = static_cast<float>(g.y[i]) - static_cast<float>(g.y[j]);
      const double uf = 2.0 * def.r - std::hypot(double(dxf), double(dyf));
      const double rel = std::abs(uf - u) / u;
      worst = std::max(worst, rel);
      sum_sq += rel * rel;
      ++count;
    }
    std::printf("float32 positions, S.G. lattice, overlap %.1e m: overlap error max %.2g%%, rms "
                "%.2g%% over %d contacts\n",
                2.0 * def.r * eps, 100 * worst, 100 * std::sqrt(sum_sq / count), count);
  }

  // (2) A b2World body at x = 0.8 m moving at 1 mm/s, stepped at the panel's dt of 1e-6 s.
  {
    b2World world(b2Vec2(0.0f, 0.0f));
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(0.8f, 0.25f);
    def.linearVelocity.Set(1e-3f, 0.0f);
    def.allowSleep = false;
    b2Body* body = world.CreateBody(&def);
    b2CircleShape circle;
    circle.m_radius = 0.005f;
    body->CreateFixture(&circle, 2000.0f);
    const int steps = 100000;
    for (int s = 0; s < steps; ++s) world.Step(1e-6f, 1, 1);
    std::printf("b2World body at x = 0.8 m, v = 1 mm/s, %d steps of 1e-6 s: moved %.3g m "
                "(expected %.3g m)\n",
                steps, double(body->GetPosition().x) - double(0.8f), 1e-3 * steps * 1e-6);
  }

  // (3) A b2World grain left to sleep: slow bodies are frozen after b2_timeToSleep.
  {
    b2World world(b2Vec2(0.0f, 0.0f));
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(0.0f, 0.0f);
    def.linearVelocity.Set(5e-3f, 0.0f);  // 5 mm/s: below b2_linearSleepTolerance (1 cm/s)
    b2Body* body = world.CreateBody(&def);
    b2CircleShape circle;
    circle.m_radius = 0.005f;
    body->CreateFixture(&circle, 2000.0f);
    double t = 0.0;
    const float dt = 1e-4f;
    while (body->IsAwake() && t < 2.0) {
      world.Step(dt, 1, 1);
      t += dt;
    }
    std::printf("b2World grain at 5 mm/s: asleep (velocity zeroed, no longer integrated) after "
                "%.3g s; velocity now %.3g m/s\n",
                t, double(body->GetLinearVelocity().x));
  }
  std::printf("b2World also clamps a step's translation to b2_maxTranslation = %.3g length "
              "units, and integrates by its own symplectic Euler with position correction\n",
              double(b2_maxTranslation));
  return 0;
}
