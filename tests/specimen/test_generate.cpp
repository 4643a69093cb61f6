// Specimen generation on small containers (the full S2-S4 checks are in
// tests/long): target porosity, fines content, equilibrium, overlaps, fines
// spread over the height, reproducibility, unreachable targets, methods b, c.
#include <gtest/gtest.h>

#include "core/packing.hpp"
#include "spec_helpers.hpp"
#include "specimen/grading.hpp"
#include "specimen/placement.hpp"
#include "sim/specimen_report.hpp"

namespace dfmdem {
namespace {

// S4-like grading, scaled down: coarse 2-2.5 mm, fines 0.5 mm, FC 15 %, in a
// cylinder D 12 mm x H 15 mm at n0 = 0.42 (about 2,400 spheres).
const char* kSmallCylinder = R"(
[simulation]
seed = 3
[container]
shape = "cylinder"
diameter = "12 mm"
height = "15 mm"
[[materials]]
name = "hard"
density = 2600
young = "5 GPa"
poisson = 0.1
friction = 0.9
[grading]
[[grading.class]]
kind = "coarse"
d_min = "2 mm"
d_max = "2.5 mm"
fraction = 0.85
[[grading.class]]
kind = "fine"
d_min = "0.5 mm"
fraction = 0.15
[specimen]
porosity = 0.42
progress = 0
[plate]
hole = "1.5 mm"
pitch = "2 mm"
[dem]
dt = "2e-7 s"
)";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

// The issue-3 checks of a specimen of kSmallCylinder (n0 0.42, FC 15 %),
// computed from positions and radii.
test::Checked expect_small_cylinder_checks(const Specimen& s, const SpecimenScenario& sc) {
  const test::Checked c = test::check_specimen(s, sc);
  EXPECT_NEAR(c.porosity, 0.42, 0.005);
  EXPECT_NEAR(c.fines_content, 0.15, 0.003);
  EXPECT_LT(c.max_overlap_rel, 0.01);
  EXPECT_LT(s.engine.unbalanced_force_ratio(), 0.01);
  EXPECT_TRUE(s.stats.equilibrium);
  // Counts within 3 % of (1 - n0) V over the grading's mean particle volume.
  const auto n = expected_counts(sc.grading, (1 - 0.42) * sc.container.volume());
  EXPECT_NEAR(c.coarse / n[0], 1.0, 0.03);
  EXPECT_NEAR(c.fine / n[1], 1.0, 0.03);
  for (std::size_t k = 0; k < c.layer_share.size(); ++k) EXPECT_NEAR(c.layer_share[k], 0.2, 0.05) << "layer " << k;
  return c;
}

TEST(Generate, GrowMethodMeetsPorosityFinesEquilibriumAndOverlap) {
  const SpecimenScenario sc = test::scenario_from(kSmallCylinder);
  const Specimen s = generate_specimen(sc);
  const test::Checked c = expect_small_cylinder_checks(s, sc);
  // The report agrees with the independent computation.
  const SpecimenReport r = measure_specimen(s.engine, sc.container, 5);
  EXPECT_NEAR(r.porosity, c.porosity, 1e-12);
  EXPECT_NEAR(r.fines_content, c.fines_content, 1e-12);
  EXPECT_NEAR(r.overlap.max_rel, c.max_overlap_rel, 1e-9);
  EXPECT_EQ(r.count_fine, c.fine);
  // Coordination from the geometry (contacts of the last force evaluation
  // against overlaps at the final positions: a few may differ).
  const double z = 2.0 * static_cast<double>(c.touching_pairs) / static_cast<double>(c.coarse + c.fine);
  EXPECT_GT(z, 0.0);
  EXPECT_NEAR(r.coordination / z, 1.0, 0.02);
}

// grow_order = "skeleton-first": the coarse grow alone, the fines are placed
// in the skeleton's pore space and grow there; same checks as above.
TEST(Generate, SkeletonFirstMeetsTheSameChecks) {
  const SpecimenScenario sc =
      test::scenario_from(replaced(kSmallCylinder, "porosity = 0.42", "porosity = 0.42\ngrow_order = \"skeleton-first\""));
  ASSERT_EQ(sc.specimen.grow_order, SpecimenSpec::GrowOrder::SkeletonFirst);
  expect_small_cylinder_checks(generate_specimen(sc), sc);
}

// grow_order = "force-biased" (for dense targets: the skeleton is packed
// geometrically to 0.99 of its size, the DEM growth completes it) with a
// porosity_tolerance: the first sample jams short of 0.33 (its skeleton jams
// at about 0.336 in this narrow cylinder), the retries land within 0.33-0.36,
// the reported porosity is the one recomputed from positions, and the
// issue's checks hold at it.
TEST(Generate, ForceBiasedRetriesWithinTheTolerance) {
  const SpecimenScenario sc = test::scenario_from(replaced(
      kSmallCylinder, "porosity = 0.42", "porosity = 0.33\nporosity_tolerance = 0.03\ngrow_order = \"force-biased\""));
  ASSERT_EQ(sc.specimen.grow_order, SpecimenSpec::GrowOrder::ForceBiased);
  const Specimen s = generate_specimen(sc);
  const test::Checked c = test::check_specimen(s, sc);
  EXPECT_GE(s.stats.attempts, 1);
  EXPECT_NEAR(s.stats.porosity_target, c.porosity, 1e-9);
  EXPECT_GT(c.porosity, 0.33);
  EXPECT_LE(c.porosity, 0.36 + 1e-3);  // sampled counts land within 1e-3 of the asked porosity
  EXPECT_NEAR(c.fines_content, 0.15, 0.003);
  EXPECT_LT(c.max_overlap_rel, 0.01);
  EXPECT_LT(s.engine.unbalanced_force_ratio(), 0.01);
  EXPECT_TRUE(s.stats.equilibrium);
  for (std::size_t k = 0; k < c.layer_share.size(); ++k) EXPECT_NEAR(c.layer_share[k], 0.2, 0.05) << "layer " << k;
}

// Without a tolerance the first jam is the answer: an error with the file,
// the target, the densest porosity reached and a hint; a tolerance too small
// to get past the jam ends the same way, at the loosest porosity it allows.
TEST(Generate, ForceBiasedJamWithoutToleranceReportsTheDensest) {
  for (const char* tol : {"", "\nporosity_tolerance = 0.004"}) {
    const SpecimenScenario sc = test::scenario_from(replaced(
        kSmallCylinder, "porosity = 0.42", std::string("porosity = 0.30") + tol + "\ngrow_order = \"force-biased\""));
    try {
      generate_specimen(sc);
      FAIL() << "n0 = 0.30 was reached" << tol;
    } catch (const UnreachablePorosity& u) {
      EXPECT_GT(u.densest, 0.30);
      EXPECT_LT(u.densest, 0.40);
      const std::string m = u.what();
      EXPECT_NE(m.find("test.toml"), std::string::npos) << m;
      EXPECT_NE(m.find(*tol ? "porosity = 0.3040 is not reachable" : "porosity = 0.3000 is not reachable"),
                std::string::npos) << m;
      EXPECT_NE(m.find("densest"), std::string::npos) << m;
      EXPECT_NE(m.find("Hint"), std::string::npos) << m;
    }
  }
}

// Placement around fixed obstacles (the fines into a grown skeleton): every
// placed sphere keeps clear of the obstacles, of the walls and of each other,
// checked by brute force.
TEST(Placement, KeepsClearOfObstacles) {
  ContainerSpec box;
  box.shape = ContainerSpec::Shape::Box;
  box.size = {0.01, 0.01, 0.01};
  const Vec3 lo = box.lo(), hi = box.hi();
  std::vector<PackingRecord> obstacles;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        PackingRecord o;
        o.x = lo + Vec3{0.0025 + 0.005 * i, 0.0025 + 0.005 * j, 0.0025 + 0.005 * k};
        o.r = 0.0022;
        obstacles.push_back(o);
      }
  std::vector<PackingRecord> small(400);
  for (auto& r : small) r.r = 0.0003;
  PlacementOptions po;
  po.obstacles = &obstacles;
  po.radius_scale = 0.8;
  const auto placed = place_spheres(box, small, 7, po);
  ASSERT_EQ(placed.size(), small.size());
  for (std::size_t a = 0; a < placed.size(); ++a) {
    const double ra = placed[a].r * po.radius_scale;
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(placed[a].x[d] - ra, lo[d] - 1e-15);
      EXPECT_LE(placed[a].x[d] + ra, hi[d] + 1e-15);
    }
    for (const auto& o : obstacles) EXPECT_GE(norm(placed[a].x - o.x), o.r + ra) << "sphere " << a;
    for (std::size_t b = a + 1; b < placed.size(); ++b) EXPECT_GE(norm(placed[a].x - placed[b].x), 2 * ra);
  }
  // Only where each fits at full size: clear of obstacles and walls at r, of each other at r * scale.
  po.obstacles_at_full_radius = true;
  const auto roomy = place_spheres(box, small, 8, po);
  ASSERT_EQ(roomy.size(), small.size());
  for (std::size_t a = 0; a < roomy.size(); ++a) {
    const double r = roomy[a].r;
    for (int d = 0; d < 3; ++d) {
      EXPECT_GE(roomy[a].x[d] - r, lo[d] - 1e-15);
      EXPECT_LE(roomy[a].x[d] + r, hi[d] + 1e-15);
    }
    for (const auto& o : obstacles) EXPECT_GE(norm(roomy[a].x - o.x), o.r + r) << "sphere " << a;
    for (std::size_t b = a + 1; b < roomy.size(); ++b) EXPECT_GE(norm(roomy[a].x - roomy[b].x), 2 * r * po.radius_scale);
  }
}

TEST(Generate, SameSeedSameSpecimenBitForBit) {
  std::string text = replaced(kSmallCylinder, "height = \"15 mm\"", "height = \"8 mm\"");
  text = replaced(text, "seed = 3", "seed = 9");
  const SpecimenScenario sc = test::scenario_from(text);
  const Specimen a = generate_specimen(sc), b = generate_specimen(sc);
  ASSERT_EQ(a.engine.particles.size(), b.engine.particles.size());
  for (std::size_t i = 0; i < a.engine.particles.size(); ++i) {
    ASSERT_EQ(a.engine.particles.id[i], b.engine.particles.id[i]);
    ASSERT_EQ(a.engine.particles.x[i], b.engine.particles.x[i]) << "particle " << i;
    ASSERT_EQ(a.engine.particles.r[i], b.engine.particles.r[i]);
  }
  const SpecimenScenario other = test::scenario_from(replaced(text, "seed = 9", "seed = 10"));
  const Specimen c = generate_specimen(other);
  bool differs = c.engine.particles.size() != a.engine.particles.size();
  for (std::size_t i = 0; !differs && i < a.engine.particles.size(); ++i) differs = !(a.engine.particles.x[i] == c.engine.particles.x[i]);
  EXPECT_TRUE(differs);
}

// S2's sizes in a small box: 0.25 cannot be reached; the error gives the densest porosity and a hint.
const char* kSmallBox = R"(
[container]
shape = "box"
size = ["5 mm", "5 mm", "7 mm"]
[[materials]]
name = "coarse"
kn = 4.5e8
kt = 8e7
[[materials]]
name = "fine"
kn = 8e5
kt = 1.8e5
[grading]
[[grading.class]]
kind = "coarse"
d_min = "1.6 mm"
d_max = "1.8 mm"
fraction = 0.95
material = "coarse"
[[grading.class]]
kind = "fine"
d_min = "0.26 mm"
d_max = "0.34 mm"
fraction = 0.05
material = "fine"
[specimen]
porosity = 0.25
progress = 0
[dem]
dt = "1e-7 s"
)";

TEST(Generate, UnreachablePorosityReportsTheDensest) {
  const SpecimenScenario sc = test::scenario_from(kSmallBox);
  try {
    generate_specimen(sc);
    FAIL() << "n0 = 0.25 was reached";
  } catch (const UnreachablePorosity& u) {
    EXPECT_GT(u.densest, 0.3);
    EXPECT_LT(u.densest, 0.55);
    const std::string m = u.what();
    EXPECT_NE(m.find("test.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("porosity = 0.2500 is not reachable"), std::string::npos) << m;
    EXPECT_NE(m.find("densest"), std::string::npos) << m;
    EXPECT_NE(m.find("Hint"), std::string::npos) << m;
  }
}

TEST(Generate, DensestModeReachesAndReportsItsPorosity) {
  double jammed = 0;  // the densest porosity the failed 0.25 attempt reports
  try {
    generate_specimen(test::scenario_from(kSmallBox));
  } catch (const UnreachablePorosity& u) {
    jammed = u.densest;
  }
  const SpecimenScenario sc = test::scenario_from(replaced(kSmallBox, "porosity = 0.25", "porosity = \"densest\""));
  const Specimen s = generate_specimen(sc);
  const test::Checked c = test::check_specimen(s, sc);
  EXPECT_GT(s.stats.attempts, 0);
  EXPECT_NEAR(s.stats.porosity_target, c.porosity, 1e-9);
  // Retries step 0.005 above each jam; with three coarse spheres across this
  // box the jamming porosity of one sample scatters by a few hundredths.
  EXPECT_NEAR(c.porosity, jammed, 0.05);
  EXPECT_NEAR(c.fines_content, 0.05, 0.003);
  EXPECT_LT(c.max_overlap_rel, 0.01);
  EXPECT_TRUE(s.stats.equilibrium);
}

TEST(Generate, DepositionSettlesBelowTheLid) {
  const SpecimenScenario sc = test::scenario_from(R"(
[container]
shape = "box"
size = ["6 mm", "6 mm", "8 mm"]
[[materials]]
kn = 1e5
kt = 5e4
[grading]
[[grading.class]]
d_min = "1.6 mm"
d_max = "1.8 mm"
fraction = 1
[specimen]
method = "deposit"
porosity = 0.6
progress = 0
)");
  const Specimen s = generate_specimen(sc);
  const test::Checked c = test::check_specimen(s, sc);
  EXPECT_NEAR(c.porosity, 0.6, 0.005);
  EXPECT_LT(c.max_overlap_rel, 0.01);
  EXPECT_TRUE(s.stats.equilibrium);
  const SpecimenReport r = measure_specimen(s.engine, sc.container, 5);
  EXPECT_LT(r.height, 8e-3);  // settled under the lid
  EXPECT_GT(r.porosity_below_top, 0.3);
}

TEST(Generate, FileMethodLoadsAPackingUnchanged) {
  const SpecimenScenario sc = test::scenario_from(replaced(kSmallCylinder, "height = \"15 mm\"", "height = \"8 mm\""));
  const Specimen s = generate_specimen(sc);
  std::vector<PackingRecord> recs;
  for (std::size_t i = 0; i < s.engine.particles.size(); ++i)
    recs.push_back({s.engine.particles.x[i], s.engine.particles.r[i], s.engine.particles.kind[i], true, s.engine.particles.mat[i]});
  const std::string path = ::testing::TempDir() + "dfmdem_specimen_in.txt";
  write_packing(path, recs);
  std::string text = replaced(kSmallCylinder, "height = \"15 mm\"", "height = \"8 mm\"");
  text = replaced(text, "porosity = 0.42", "porosity = 0.42\nmethod = \"file\"\npacking = \"" + path + "\"");
  // As read: positions exactly those of the file.
  const SpecimenScenario sf = test::scenario_from(replaced(text, "method = \"file\"", "method = \"file\"\nrelax = false"));
  const Specimen l = generate_specimen(sf);
  ASSERT_EQ(l.engine.particles.size(), recs.size());
  const Packing back = read_packing(path);
  for (std::size_t k = 0; k < recs.size(); ++k) {  // particle ids follow the file's order
    const auto i = static_cast<std::size_t>(l.engine.particles.index_of(static_cast<std::int64_t>(k)));
    EXPECT_EQ(l.engine.particles.x[i], back.spheres[k].x);
    EXPECT_EQ(l.engine.particles.kind[i], recs[k].kind);
  }
  EXPECT_NEAR(test::check_specimen(l, sf).porosity, test::check_specimen(s, sc).porosity, 1e-9);
  // Without a porosity key the target is the loaded packing's own porosity.
  const SpecimenScenario sn =
      test::scenario_from(replaced(replaced(text, "porosity = 0.42\n", ""), "method = \"file\"", "method = \"file\"\nrelax = false"));
  EXPECT_TRUE(sn.specimen.porosity_as_loaded);
  const Specimen n = generate_specimen(sn);
  EXPECT_NEAR(n.stats.porosity_target, test::check_specimen(n, sn).porosity, 1e-12);
  EXPECT_NEAR(n.stats.porosity_target, test::check_specimen(s, sc).porosity, 1e-9);
  // Other methods still require it, naming the key.
  try {
    test::scenario_from(replaced(replaced(kSmallCylinder, "height = \"15 mm\"", "height = \"8 mm\""), "porosity = 0.42\n", ""));
    ADD_FAILURE() << "a grow scenario without porosity was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("specimen.porosity"), std::string::npos) << e.what();
  }
  // Relaxed (default): the tangential springs the file cannot hold build up
  // again; equilibrium after small displacements.
  const Specimen m = generate_specimen(test::scenario_from(text));
  EXPECT_LT(m.engine.unbalanced_force_ratio(), 0.01);
  double moved = 0;
  for (std::size_t k = 0; k < recs.size(); ++k) {
    const auto i = static_cast<std::size_t>(m.engine.particles.index_of(static_cast<std::int64_t>(k)));
    moved = std::max(moved, norm(m.engine.particles.x[i] - back.spheres[k].x) / back.spheres[k].r);
  }
  EXPECT_LT(moved, 0.5);

  // Damaged packing files (issue 18) are refused as bad input naming the
  // file, the line and the key: a last line cut mid-number (a radius of 9
  // m), a duplicated line, a sphere outside the container.
  const Packing good = read_packing(path);
  const auto refused = [&](const std::string& name, std::vector<PackingRecord> spheres, const std::string& fragment) {
    const std::string bad = ::testing::TempDir() + name;
    write_packing(bad, spheres);
    std::string t = replaced(text, path, bad);
    try {
      generate_specimen(test::scenario_from(t));
      ADD_FAILURE() << name << " was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
      EXPECT_NE(what.find(bad + ":"), std::string::npos) << what;
      EXPECT_NE(what.find("specimen.packing"), std::string::npos) << what;
    }
  };
  std::vector<PackingRecord> cut = good.spheres;
  cut.back().r = 9.0;
  refused("dfmdem_cut.txt", cut, "sphere diameter 18000 mm lies outside");
  std::vector<PackingRecord> twice = good.spheres;
  twice.push_back(twice.front());
  refused("dfmdem_twice.txt", twice, "a duplicate");
  std::vector<PackingRecord> out = good.spheres;
  out.front().x.x += 0.05;  // 50 mm off the axis
  refused("dfmdem_out.txt", out, "beyond the container");
}

}  // namespace
}  // namespace dfmdem

namespace dfmdem {

// [specimen] rest (issue 13; true by default for grown specimens of
// suffusion scenarios): the specimen settles on the outlet
// plate with the top wall off and buoyancy (a suffusion scenario). Checks
// of issue 13: the middle-layer mean stress within 0.5-2x the weight above
// (it is ~100x before), fewer than 20 % of the fines without contact (83 %
// before), porosity and fines content within the issue-3 tolerances, on the
// base wall. On the outlet plate (holes 1.5 mm; the fines, 0.5 mm, must pass
// them) the fines that fall through while the specimen settles are counted
// and removed. Printed beside the specimen without the rest stage.
TEST(Generate, RestStageReleasesStressAndLandsFines) {
  std::string text = kSmallCylinder;
  text = replaced(text, "[simulation]\n", "[simulation]\nkind = \"suffusion\"\n");
  const std::string with_plate = text;
  text = replaced(text, "[plate]\nhole = \"1.5 mm\"\npitch = \"2 mm\"\n", "");  // the base wall
  const SpecimenScenario plain = test::scenario_from(replaced(text, "progress = 0", "progress = 0\nrest = false"));
  const SpecimenScenario rest = test::scenario_from(replaced(text, "progress = 0", "progress = 0\nrest_max_steps = 150000"));
  const Specimen a = generate_specimen(plain);
  const Specimen b = generate_specimen(rest, [](const std::string& s) { std::printf("%s\n", s.c_str()); });
  const SpecimenReport ra = measure_specimen(a.engine, plain.container, 5, 999.75);
  const SpecimenReport rb = measure_specimen(b.engine, rest.container, 5, 999.75);
  for (const auto* r : {&ra, &rb})
    std::printf("%s: porosity %.4f, FC %.4f, fines without contact %.3f (< 2: %.3f), middle layer mean stress %.4g Pa, "
                "vertical %.4g Pa, geostatic %.4g Pa, K %.3f\n",
                r == &ra ? "as grown" : "at rest", r->porosity, r->fines_content, r->fines_no_contact_share,
                r->fines_under_two_contacts_share, r->mean_stress_mid, r->vertical_stress_mid,
                r->geostatic_stress_mid, r->earth_pressure_mid);
  std::printf("rest stage: %llu steps, %zu grains landed, %zu fell through the plate, walls carry %.4f of the weight, "
              "at rest: %d\n",
              static_cast<unsigned long long>(b.stats.steps_rest), b.stats.rest_dropped, b.stats.rest_fell_through,
              b.stats.rest_load_ratio, b.stats.at_rest ? 1 : 0);
  EXPECT_GT(b.stats.steps_rest, 0u);
  EXPECT_TRUE(b.stats.at_rest);
  // The weight the walls do not carry is on grains without contact or held
  // by the damping of creeping grains; what is left is inertia, small at rest.
  std::printf("rest: walls %.4f + without contact %.4f + damping %.4f\n", b.stats.rest_load_ratio,
              b.stats.rest_loose_weight_share, b.stats.rest_creep_share);
  EXPECT_NEAR(b.stats.rest_load_ratio + b.stats.rest_loose_weight_share + b.stats.rest_creep_share, 1.0, 0.01);
  EXPECT_GT(ra.mean_stress_mid, 20 * ra.geostatic_stress_mid) << "the grown specimen holds locked-in stresses";
  EXPECT_GT(rb.mean_stress_mid, 0.5 * rb.geostatic_stress_mid);
  EXPECT_LT(rb.mean_stress_mid, 2.0 * rb.geostatic_stress_mid);
  EXPECT_LT(rb.fines_no_contact_share, 0.2);
  EXPECT_EQ(b.stats.rest_fell_through, 0u);
  EXPECT_NEAR(rb.porosity, 0.42, 0.005);
  EXPECT_NEAR(rb.fines_content, 0.15, 0.003);
  // On the plate.
  const SpecimenScenario on_plate =
      test::scenario_from(replaced(with_plate, "progress = 0", "progress = 0\nrest_max_steps = 150000"));
  const Specimen c = generate_specimen(on_plate);
  const SpecimenReport rc = measure_specimen(c.engine, on_plate.container, 5, 999.75);
  std::printf("on the plate: %zu fines fell through, fines without contact %.3f, mean stress %.4g Pa, geostatic %.4g Pa\n",
              c.stats.rest_fell_through, rc.fines_no_contact_share, rc.mean_stress_mid, rc.geostatic_stress_mid);
  bool plate = false;
  for (const Wall& w : c.engine.walls) plate = plate || w.name == "plate";
  EXPECT_TRUE(plate) << "the specimen rests on the run's outlet plate";
  EXPECT_GT(c.stats.rest_fell_through, 0u);
  EXPECT_EQ(ra.count_fine - rc.count_fine, c.stats.rest_fell_through) << "every fine lost is counted";
  EXPECT_EQ(ra.count_coarse, rc.count_coarse);
  EXPECT_LT(rc.fines_no_contact_share, 0.2);
}

}  // namespace dfmdem
