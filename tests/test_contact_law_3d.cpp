// The 3D contact law (src/contact_law_3d.hpp): the Delassus block of two spheres against the
// impulse–momentum law, and the local solution against its optimality conditions: stick
// inside the cones, sliding and rolling against the velocity on them, the torsion clamp, the
// shifted Signorini condition with cohesion.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact_law_3d.hpp"

namespace compacta {
namespace {

// A sphere of radius r and density 1: m = 4/3 π r³, I = 2/5 m r².
struct Sphere {
  double m, inertia, r;
  Vec3 v{}, w{};
};
Sphere sphere(double r) {
  const double m = 4.0 / 3.0 * M_PI * r * r * r;
  return {m, 0.4 * m * r * r, r};
}

// The contact velocities of PHYSICS.md §3 in 3D (contact_law_3d.hpp).
struct ContactVelocity {
  double un;
  Vec3 ut, wr;
  double wo;
};
ContactVelocity velocities(const Sphere& a, const Sphere& b, Vec3 n) {
  const Vec3 dv = b.v - a.v;
  const Vec3 dw = b.w - a.w;
  return {dot(dv, n), tangential_part(dv, n) - cross(b.r * b.w + a.r * a.w, n),
          tangential_part(dw, n), dot(dw, n)};
}
// The impulses on b at its contact point −r_b n (their opposite on a at r_a n), and the
// torque impulses P_r + P_o n on b (their opposite on a).
void apply(Sphere& a, Sphere& b, Vec3 n, double pn, Vec3 pt, Vec3 pr, double po) {
  const Vec3 p = pn * n + pt;
  b.v += (1.0 / b.m) * p;
  a.v -= (1.0 / a.m) * p;
  b.w += (1.0 / b.inertia) * (cross(-b.r * n, p) + pr + po * n);
  a.w += (1.0 / a.inertia) * (cross(a.r * n, -1.0 * p) - pr - po * n);
}

Vec3 unit(Vec3 a) {
  return (1.0 / norm(a)) * a;
}
void expect_near(Vec3 a, Vec3 b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(ContactLaw3D, DelassusBlockIsTheChangeOfTheContactVelocitiesUnderUnitImpulses) {
  // Two unequal spheres, a tilted normal: each unit impulse changes the velocities as the block
  // says, including the coupling c n × P of the tangential and rolling rows.
  Sphere a = sphere(0.7), b = sphere(1.3);
  const Vec3 n = unit({0.3, -0.5, 0.8});
  const Vec3 e = unit(cross(n, {1.0, 0.0, 0.0}));  // a unit vector in the tangent plane
  const Delassus3 w = delassus_3d(1.0 / a.m, 1.0 / a.inertia, a.r, 1.0 / b.m, 1.0 / b.inertia, b.r);
  ASSERT_NE(w.c, 0.0);
  {
    Sphere x = a, y = b;
    apply(x, y, n, 1.0, {}, {}, 0.0);
    const ContactVelocity u = velocities(x, y, n);
    EXPECT_NEAR(u.un, w.w_nn, 1e-14);
    expect_near(u.ut, {}, 1e-14);
    expect_near(u.wr, {}, 1e-14);
  }
  {
    Sphere x = a, y = b;
    apply(x, y, n, 0.0, e, {}, 0.0);
    const ContactVelocity u = velocities(x, y, n);
    EXPECT_NEAR(u.un, 0.0, 1e-14);
    expect_near(u.ut, w.w_tt * e, 1e-13);
    expect_near(u.wr, -w.c * cross(n, e), 1e-13);
    EXPECT_NEAR(u.wo, 0.0, 1e-14);
  }
  {
    Sphere x = a, y = b;
    apply(x, y, n, 0.0, {}, e, 0.0);
    const ContactVelocity u = velocities(x, y, n);
    expect_near(u.ut, w.c * cross(n, e), 1e-13);
    expect_near(u.wr, w.w_rr * e, 1e-13);
    EXPECT_NEAR(u.wo, 0.0, 1e-14);
  }
  {
    Sphere x = a, y = b;
    apply(x, y, n, 0.0, {}, {}, 1.0);
    const ContactVelocity u = velocities(x, y, n);
    expect_near(u.ut, {}, 1e-14);
    expect_near(u.wr, {}, 1e-14);
    EXPECT_NEAR(u.wo, w.w_rr, 1e-13);
  }
  // Equal spheres: no coupling.
  const Sphere s = sphere(1.0);
  EXPECT_EQ(delassus_3d(1 / s.m, 1 / s.inertia, s.r, 1 / s.m, 1 / s.inertia, s.r).c, 0.0);
}

// The optimality conditions of the cone problem at x with velocities g = W x + b.
void expect_kkt(const Delassus3& w, Vec3 n, Vec3 bt_free, Vec3 br_free, double bt, double br,
                const Tangential3& s) {
  const Vec3 gt = bt_free + w.w_tt * s.t + w.c * cross(n, s.r);
  const Vec3 gr = br_free + w.w_rr * s.r - w.c * cross(n, s.t);
  const double scale = norm(bt_free) + norm(br_free) + 1e-300;
  EXPECT_LE(norm(s.t), bt * (1.0 + 1e-12));
  EXPECT_LE(norm(s.r), br * (1.0 + 1e-12));
  EXPECT_NEAR(dot(s.t, n), 0.0, 1e-12 * (bt + 1));
  EXPECT_NEAR(dot(s.r, n), 0.0, 1e-12 * (br + 1));
  for (const auto& [x, g, bound] : {std::tuple{s.t, gt, bt}, std::tuple{s.r, gr, br}}) {
    if (norm(x) < bound * (1.0 - 1e-9)) {
      EXPECT_LE(norm(g), 1e-9 * scale);  // stick / locked: no relative motion
    } else if (norm(g) > 1e-9 * scale) {
      // sliding / rolling: the impulse opposes the velocity, g = −λ x with λ ≥ 0
      EXPECT_NEAR(dot(unit(g), unit(x)), -1.0, 1e-8);
    }
  }
}

TEST(ContactLaw3D, EqualSpheresStickInsideTheConeAndSlideAgainstTheVelocityOnIt) {
  const Sphere s = sphere(1.0);
  const Delassus3 w = delassus_3d(1 / s.m, 1 / s.inertia, s.r, 1 / s.m, 1 / s.inertia, s.r);
  const Vec3 n{0.0, 0.0, 1.0};
  const Vec3 ut{0.3, -0.4, 0.0}, wr{-0.2, 0.1, 0.0};
  // Wide cones: the impulses stop the relative motion, P = −u/W.
  Tangential3 a = solve_tangential_3d(w, n, ut, wr, 10.0, 10.0);
  expect_near(a.t, (-1.0 / w.w_tt) * ut, 1e-15);
  expect_near(a.r, (-1.0 / w.w_rr) * wr, 1e-15);
  EXPECT_EQ(a.state, 0);
  // Narrow cones: on the bound, against the free velocity, whatever its direction (a disk,
  // not a box: the impulse is not clamped per axis).
  const double bt = 0.1 * norm(ut) / w.w_tt, br = 0.1 * norm(wr) / w.w_rr;
  Tangential3 b = solve_tangential_3d(w, n, ut, wr, bt, br);
  expect_near(b.t, -bt * unit(ut), 1e-15);
  expect_near(b.r, -br * unit(wr), 1e-15);
  EXPECT_EQ(b.state, kSliding | kRolling);
  expect_kkt(w, n, ut, wr, bt, br, b);
}

TEST(ContactLaw3D, SphereOnAWallSolvesTheCoupledConesExactly) {
  // The wall (i: infinite mass) couples the rows: c = r/I, rate c²/(w_tt w_rr) = 5/7. Random
  // free velocities and bounds: the solution satisfies the optimality conditions.
  const Sphere s = sphere(0.5);
  const Delassus3 w = delassus_3d(0.0, 0.0, 0.0, 1 / s.m, 1 / s.inertia, s.r);
  EXPECT_NEAR(w.c * w.c / (w.w_tt * w.w_rr), 5.0 / 7.0, 1e-14);
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int on_both = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 n = unit({u(gen), u(gen), u(gen)});
    const Vec3 ut = tangential_part({u(gen), u(gen), u(gen)}, n);
    const Vec3 wr = tangential_part({u(gen), u(gen), u(gen)}, n);
    const double bt = std::abs(u(gen)) / w.w_tt, br = std::abs(u(gen)) / w.w_rr;
    const Tangential3 sol = solve_tangential_3d(w, n, ut, wr, bt, br);
    SCOPED_TRACE(k);
    expect_kkt(w, n, ut, wr, bt, br, sol);
    if (sol.state == (kSliding | kRolling)) ++on_both;
  }
  EXPECT_GT(on_both, 10);  // the case with both cones active was exercised
}

TEST(ContactLaw3D, LocalSolutionHoldsANeckInTensionUpToFcAndTwistsAtTheTorsionBound) {
  const Sphere s = sphere(1.0);
  const Delassus3 w = delassus_3d(1 / s.m, 1 / s.inertia, s.r, 1 / s.m, 1 / s.inertia, s.r);
  ContactFree3 f;
  f.n = {0.0, 1.0, 0.0};
  f.cohesion_impulse = 0.01;  // F_c Δt
  f.mu = 0.5;
  f.roll_arm = 0.1;
  f.torsion_arm = 0.05;
  // Pulled apart gently: the neck holds, P_n = −u_n/W_nn > −F_c Δt.
  f.un = 0.5 * f.cohesion_impulse * w.w_nn;
  LocalSolution3 a = local_solution_3d(w, f);
  EXPECT_NEAR(a.pn, -0.5 * f.cohesion_impulse, 1e-15);
  EXPECT_TRUE(a.state & kClosed);
  // Pulled hard: the contact opens at the tension bound, no friction (P̂_n = 0).
  f.un = 3.0 * f.cohesion_impulse * w.w_nn;
  f.ut = {0.1, 0.0, 0.2};
  LocalSolution3 b = local_solution_3d(w, f);
  EXPECT_EQ(b.pn, -f.cohesion_impulse);
  EXPECT_EQ(b.state, kOpen);
  expect_near(b.t, {}, 0.0);
  // Pressed, spinning about n faster than torsion friction can stop in one step: the torsion
  // impulse sits at μ_o r̄ P̂_n against the spin.
  f.un = -1.0;
  f.ut = {};
  f.wo = 2.0;
  LocalSolution3 c = local_solution_3d(w, f);
  const double phat = c.pn + f.cohesion_impulse;
  EXPECT_NEAR(c.pn, 1.0 / w.w_nn, 1e-14);
  EXPECT_NEAR(c.o, -f.torsion_arm * phat, 1e-15);
  EXPECT_TRUE(c.state & kTwisting);
  // A slow spin is stopped: P_o = −ω_o/W.
  f.wo = 1e-4;
  EXPECT_NEAR(local_solution_3d(w, f).o, -1e-4 / w.w_rr, 1e-18);
}

}  // namespace
}  // namespace compacta
