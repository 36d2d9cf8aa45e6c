#include "two_body_box2d.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <string>

#include "closed_forms.h"
#include "grains.h"

namespace rolldem {

namespace {

using namespace two_body_case;
constexpr int kVelocityIterations = 8, kPositionIterations = 3;

double sphere_mass() { return mass_properties(MassModel::sphere, density, radius, 1.0).m; }

struct Ball {
  b2World world{b2Vec2(0.0f, 0.0f)};
  b2Body* body = nullptr;
  b2Fixture* fixture = nullptr;
};

// Box2D's edge carries a skin of b2_polygonRadius = 2 b2_linearSlop = 1 cm (m): a circle rests
// on it at y = r + skin, twice the grain's radius above the line. The cases start the grain
// there (started at y = r, inside the skin, the position solver throws it up first).
constexpr double kSkin = b2_polygonRadius;

// A static edge y = 0 and the grain at (0, y0) with velocity v and spin omega, friction mu and
// restitution e (the ground's are 0 and mu: Box2D mixes friction as sqrt(mu_a mu_b), restitution
// as the larger).
void build(Ball& b, double y0, b2Vec2 v, double omega, double mu, double e, double threshold,
           double gravity) {
  b.world.SetGravity(b2Vec2(0.0f, static_cast<float>(-gravity)));
  b2BodyDef ground_def;
  b2Body* ground = b.world.CreateBody(&ground_def);
  b2EdgeShape edge;
  edge.SetTwoSided(b2Vec2(-10.0f, 0.0f), b2Vec2(10.0f, 0.0f));
  b2FixtureDef ground_fixture;
  ground_fixture.shape = &edge;
  ground_fixture.friction = static_cast<float>(mu);
  ground_fixture.restitution = 0.0f;
  ground_fixture.restitutionThreshold = static_cast<float>(threshold);
  ground->CreateFixture(&ground_fixture);

  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(0.0f, static_cast<float>(y0));
  def.linearVelocity = v;
  def.angularVelocity = static_cast<float>(omega);
  b.body = b.world.CreateBody(&def);
  b2CircleShape circle;
  circle.m_radius = static_cast<float>(radius);
  b2FixtureDef fixture;
  fixture.shape = &circle;
  // The sphere's mass on Box2D's area: density m / (pi r^2) per unit area.
  fixture.density = static_cast<float>(sphere_mass() / (std::numbers::pi * radius * radius));
  fixture.friction = static_cast<float>(mu);
  fixture.restitution = static_cast<float>(e);
  fixture.restitutionThreshold = static_cast<float>(threshold);
  b.fixture = b.body->CreateFixture(&fixture);
}

bool touching(b2Body* body) {
  for (b2ContactEdge* e = body->GetContactList(); e; e = e->next)
    if (e->contact->IsTouching()) return true;
  return false;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::vector<TwoBodyRow> run_box2d_two_body(double dt) {
  const double m = sphere_mass(), c_n = 2.0 * zeta * std::sqrt(k_n * m);
  const float h = static_cast<float>(dt);
  TwoBodyRow base;
  base.dt = dt;
  base.dt_over_critical = NAN;  // a rigid-contact solver has no explicit stability limit
  base.dt_over_contact = dt / (std::numbers::pi * std::sqrt(m / k_n));
  std::vector<TwoBodyRow> rows;
  auto add = [&](const char* case_name, const std::string& engine, double measured, double want,
                 double wall, std::string note) {
    TwoBodyRow r = base;
    r.case_name = case_name;
    r.engine = engine;
    r.measured = measured;
    r.closed_form = want;
    r.rel_error = relative_error(measured, want);
    r.wall_seconds = wall;
    r.note = std::move(note);
    rows.push_back(r);
  };

  // Head-on impact, asked for the closed form's restitution: with the default threshold
  // (1 m/s > 0.4 m/s) and without it.
  const ImpactClosedForm impact = impact_closed_form(k_n, c_n, m, impact_speed);
  for (const double threshold : {1.0, 0.0}) {
    const auto start = std::chrono::steady_clock::now();
    Ball b;
    const double gap = 0.01;  // m of free flight
    build(b, radius + kSkin + gap, b2Vec2(0.0f, static_cast<float>(-impact_speed)), 0.0, 0.0,
          impact.restitution, threshold, 0.0);
    const double t_end = gap / impact_speed + 0.05;
    int contact_steps = 0;
    bool separated = false, met = false;
    for (double t = 0.0; t < t_end; t += dt) {
      b.world.Step(h, kVelocityIterations, kPositionIterations);
      const bool now = touching(b.body);
      if (now) ++contact_steps;
      if (met && !now) separated = true;
      met = met || now;
      if (separated) break;
    }
    const double wall = seconds_since(start);
    const std::string engine = threshold > 0.0 ? "box2d" : "box2d-threshold-0";
    const double e = b.body->GetLinearVelocity().y / impact_speed;
    add("restitution", engine, e, impact.restitution, wall,
        threshold > 0.0 ? "v0 0.4 m/s below restitutionThreshold 1 m/s: plastic" : "");
    add("contact-time", engine, separated ? contact_steps * dt : NAN, impact.t_overlap, wall,
        separated ? "rigid contact: touching for whole steps" : "never separates (plastic)");
  }

  // Oblique impacts against Box2D's disk inertia I: sliding throughout (restitution the damped
  // impact's), and sticking (undamped, e = 1; the compliant closed form reverses the slip, a rigid
  // contact can at best stop it: half the spin).
  auto oblique = [&](const char* case_name, double v_t, double e, double threshold,
                     double (*closed_form_spin)(double e, double v_t, double I)) {
    const auto start = std::chrono::steady_clock::now();
    Ball b;
    build(b, radius + kSkin + 0.002, b2Vec2(static_cast<float>(v_t), static_cast<float>(-oblique_v_n)),
          0.0, mu_s, e, threshold, 0.0);
    for (double t = 0.0; t < 0.002 / oblique_v_n + 0.02; t += dt)
      b.world.Step(h, kVelocityIterations, kPositionIterations);
    const double I = b.body->GetInertia();  // about the centre (the body's origin)
    add(case_name, threshold > 0.0 ? "box2d" : "box2d-threshold-0", b.body->GetAngularVelocity(),
        closed_form_spin(e, v_t, I), seconds_since(start),
        threshold > 0.0 ? "v_n 0.2 m/s below restitutionThreshold: e = 0 in the friction impulse" : "");
  };
  const double e_oblique = impact_closed_form(k_n, c_n, m, oblique_v_n).restitution;
  for (const double threshold : {1.0, 0.0}) {
    oblique("oblique-spin", oblique_v_t, e_oblique, threshold, [](double e, double v_t, double I) {
      const double m = sphere_mass();
      return oblique_sliding_closed_form(e, oblique_v_n, v_t, mu_s, m, I, radius).omega_after;
    });
    oblique("oblique-spin-sticking", sticking_v_t, 1.0, threshold, [](double, double v_t, double I) {
      const double m = sphere_mass();
      return oblique_sticking_closed_form(k_n, oblique_v_n, v_t, mu_s, m, I, radius).omega_after;
    });
  }

  // Rolling to a stop on the edge under gravity.
  for (const bool damped : {false, true}) {
    const auto start = std::chrono::steady_clock::now();
    Ball b;
    build(b, radius + kSkin, b2Vec2(static_cast<float>(roll_speed), 0.0f), -roll_speed / radius,
          mu_s, 0.0, 1.0, gravity);
    const double I = b.body->GetInertia();
    const RollToStopClosedForm f = roll_to_stop_closed_form(eccentricity, gravity, roll_speed, m, I, radius);
    if (damped) {
      const double k = roll_speed / f.d_stop;  // 1/s: v0 / k = d_stop
      b.body->SetAngularDamping(static_cast<float>(k * (I + m * radius * radius) / I));
    }
    // Long enough for Box2D's sleep rule (b2_timeToSleep 0.5 s below b2_linearSleepTolerance
    // 0.01 m/s, which v0 = 0.01 m/s sits at) to act.
    const double t_end = std::max(10.0 * f.t_stop, 1.0);
    double t = 0.0;
    for (; t < t_end && b.body->IsAwake(); t += dt)
      b.world.Step(h, kVelocityIterations, kPositionIterations);
    const double x = b.body->GetPosition().x;
    std::string note;
    if (!b.body->IsAwake()) {
      char s[160];
      std::snprintf(s, sizeof s, "put to sleep at t = %.3g s (%.2g t_stop): stopped by the sleep rule",
                    t, t / f.t_stop);
      note = s;
    } else {
      char s[160];
      std::snprintf(s, sizeof s, "%s: still moving at %.3g m/s after %.3g s (%.3g t_stop)",
                    damped ? "exponential decay" : "no rolling resistance",
                    b.body->GetLinearVelocity().x, t, t / f.t_stop);
      note = s;
    }
    add("roll-stop-distance", damped ? "box2d-angular-damping" : "box2d", x, f.d_stop,
        seconds_since(start), note);
  }
  return rows;
}

}  // namespace rolldem
