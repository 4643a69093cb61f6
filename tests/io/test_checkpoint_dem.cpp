// DEM restart: an engine saved mid-run (with no special call at the
// checkpoint moment) and loaded into a fresh one continues bitwise like the
// uninterrupted run (same thread count): neighbour lists between rebuilds,
// tangential history, re-sorting, removed (retired) ids and a moving wall
// included.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <tuple>

#include "../dem/helpers.hpp"
#include "sim/checkpoint_dem.hpp"

namespace dfmdem {
namespace {

// A few hundred frictional spheres thrown down into a box under strong
// gravity (a pile within a few thousand steps); the lid moves down. Same
// construction every call (fixed seed): the restarted run's engine.
DemEngine settling_box(int threads) {
  DemEngine e;
  e.materials = {test::material(2e5, 1e5, 0.5, 0.3), test::material(2e5, 1e5, 0.3, 0.3)};
  const Vec3 lo{0, 0, 0}, hi{0.012, 0.012, 0.02};
  e.walls = make_box(lo, hi, 1);
  e.walls[5].velocity = {0, 0, -0.05};  // zmax
  test::random_spheres(e, 300, 0.6e-3, 1.0e-3, lo, hi, 7);
  for (std::size_t i = 0; i < e.particles.size(); ++i)
    e.particles.v[i] = {0.1 * std::sin(3.0 * i), 0.1 * std::cos(5.0 * i), -0.3};
  e.settings.gravity = {0, 0, -300};
  e.settings.dt = 1e-6;
  e.settings.threads = threads;
  e.settings.damping_fraction = 0.01;
  e.prepare();
  e.settings.dt = 0.4 * e.time_step_limit().dt_crit;
  return e;
}

template <class T>
bool bitwise_equal(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Touching contacts as (row id, partner id or -1 - wall, fn, ft), in list order.
std::vector<std::tuple<std::int64_t, std::int64_t, double, double, double, double>> contacts(
    const DemEngine& e) {
  std::vector<std::tuple<std::int64_t, std::int64_t, double, double, double, double>> out;
  e.for_each_contact([&](const ContactView& c) {
    const std::int64_t j = c.j >= 0 ? e.particles.id[c.j] : c.j;
    out.emplace_back(e.particles.id[c.i], j, c.fn, c.ft.x, c.ft.y, c.ft.z);
  });
  return out;
}

void expect_same_state(const DemEngine& a, const DemEngine& b) {
  const ParticleStore &A = a.particles, &B = b.particles;
  EXPECT_TRUE(bitwise_equal(A.x, B.x));
  EXPECT_TRUE(bitwise_equal(A.v, B.v));
  EXPECT_TRUE(bitwise_equal(A.w, B.w));
  EXPECT_TRUE(bitwise_equal(A.f, B.f));
  EXPECT_TRUE(bitwise_equal(A.t, B.t));
  EXPECT_TRUE(bitwise_equal(A.r, B.r));
  EXPECT_TRUE(bitwise_equal(A.eta, B.eta));
  EXPECT_TRUE(bitwise_equal(A.id, B.id));
  EXPECT_EQ(A.next_id(), B.next_id());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.list_builds(), b.list_builds());
  EXPECT_EQ(a.list_pairs(), b.list_pairs());
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t k = 0; k < a.walls.size(); ++k) {
    EXPECT_EQ(std::memcmp(&a.walls[k].force, &b.walls[k].force, sizeof(Vec3)), 0) << k;
    EXPECT_EQ(a.walls[k].contacts, b.walls[k].contacts) << k;
  }
  const auto pa = std::get<PlaneGeom>(a.walls[5].geom).point;
  const auto pb = std::get<PlaneGeom>(b.walls[5].geom).point;
  EXPECT_EQ(pa.z, pb.z);
  EXPECT_TRUE(contacts(a) == contacts(b));
}

void save(const DemEngine& e, const std::string& path) {
  BinaryWriter w(path);
  save_engine(w, e);
  w.commit();
}

// Steps until the next step would rebuild the lists (or `limit` steps).
void run_until_rebuild_due(DemEngine& e, int limit) {
  for (int s = 0; s < limit; ++s) {
    const std::uint64_t builds = e.list_builds();
    DemEngine probe = e;
    probe.step();
    if (probe.list_builds() != builds) return;
    e.step();
  }
}

enum class Removal { None, Early, AtCheckpoint };

// The reference engine `a` runs on without any special call at the
// checkpoint: save_engine() alone captures it.
void restart_matches(int threads, Removal removal) {
  const std::string path = ::testing::TempDir() + "dfmdem_dem_" + std::to_string(threads) +
                           (removal == Removal::None ? "" : "r") + ".ckpt";
  DemEngine a = settling_box(threads);
  a.run(3000);
  std::int64_t removed = -1;
  if (removal == Removal::Early) {
    removed = a.particles.id[17];
    a.remove_particle(17);
  }
  a.run(1500);
  if (removal == Removal::AtCheckpoint) {  // stale lists saved: the rebuild is due
    removed = a.particles.id[17];
    a.remove_particle(17);
  }
  save(a, path);
  // The history is not trivial: springs of many touching contacts.
  const auto hist = a.pair_history();
  std::printf(
      "%d threads: %zu touching pairs, %zu wall contacts, %llu list builds at the checkpoint\n",
      threads, hist.size(), a.wall_history().size(),
      static_cast<unsigned long long>(a.list_builds()));
  ASSERT_GT(hist.size(), 100u);
  ASSERT_GT(a.wall_history().size(), 10u);
  std::size_t loaded_springs = 0;
  for (const auto& h : hist) loaded_springs += norm2(h.ft) > 0;
  ASSERT_GT(loaded_springs, 50u);

  DemEngine b = settling_box(threads);  // the scenario's start, prepared
  b.run(10);                            // and not even at its start
  {
    BinaryReader r(path);
    load_engine(r, b);
  }
  EXPECT_EQ(b.steps(), a.steps());
  EXPECT_EQ(b.list_builds(), a.list_builds());
  if (removal != Removal::None) {
    EXPECT_EQ(b.particles.index_of(removed), -1);
    EXPECT_EQ(b.particles.size(), 299u);
  }
  const std::uint64_t builds0 = a.list_builds();
  for (int chunk = 0; chunk < 4; ++chunk) {
    a.run(1000);
    b.run(1000);
    EXPECT_EQ(a.list_builds(), b.list_builds()) << chunk;
  }
  EXPECT_GT(a.list_builds(), builds0 + static_cast<std::uint64_t>(a.settings.sort_every));
  expect_same_state(a, b);
  // New particles get fresh ids in both: the retired id is not reused.
  const std::size_t ia = a.particles.add({0.006, 0.006, 0.02}, 1e-3, 2650, 0);
  const std::size_t ib = b.particles.add({0.006, 0.006, 0.02}, 1e-3, 2650, 0);
  EXPECT_EQ(a.particles.id[ia], b.particles.id[ib]);
  EXPECT_EQ(a.particles.id[ia], 300);
}

// The message load_engine throws on `path`, or "" (and a failure) when it loads.
std::string dem_load_error(const std::string& path, DemEngine& into) {
  BinaryReader r(path);
  try {
    load_engine(r, into);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(CheckpointDem, RestartIsBitwiseOneThread) {
  restart_matches(1, Removal::None);
}
TEST(CheckpointDem, RestartIsBitwiseTwoThreads) {
  restart_matches(2, Removal::None);
}
TEST(CheckpointDem, RestartWithRemovedParticleIsBitwise) {
  restart_matches(1, Removal::Early);
  restart_matches(2, Removal::Early);
  restart_matches(2, Removal::AtCheckpoint);
}

// A checkpoint between two list rebuilds: the restored engine keeps the
// lists (no rebuild at its first steps) and rebuilds exactly when the
// original does, also with the rebuild due at the very next step.
TEST(CheckpointDem, CheckpointBetweenRebuildsKeepsTheLists) {
  for (int threads : {1, 2}) {
    for (bool due : {false, true}) {
      SCOPED_TRACE(::testing::Message() << threads << " threads, rebuild due " << due);
      const std::string path = ::testing::TempDir() + "dfmdem_dem_between.ckpt";
      DemEngine a = settling_box(threads);
      a.run(2500);
      // Just after a rebuild, so that the next one is some steps away.
      const std::uint64_t before = a.list_builds();
      for (int s = 0; s < 2000 && a.list_builds() == before; ++s) a.step();
      ASSERT_GT(a.list_builds(), before);
      a.run(3);
      if (due) run_until_rebuild_due(a, 2000);
      const std::uint64_t at_ckpt = a.list_builds();
      save(a, path);

      DemEngine b = settling_box(threads);
      b.run(10);
      {
        BinaryReader r(path);
        load_engine(r, b);
      }
      EXPECT_EQ(b.list_builds(), at_ckpt);
      EXPECT_EQ(b.list_pairs(), a.list_pairs());
      EXPECT_EQ(b.wall_list_entries(), a.wall_list_entries());
      a.step();
      b.step();
      EXPECT_EQ(a.list_builds(), at_ckpt + (due ? 1u : 0u));
      EXPECT_EQ(b.list_builds(), a.list_builds());
      if (!due) {  // the lists of the checkpoint still in use, bitwise
        EXPECT_TRUE(bitwise_equal(a.particles.f, b.particles.f));
        EXPECT_TRUE(bitwise_equal(a.particles.x, b.particles.x));
      }
      for (int chunk = 0; chunk < 3; ++chunk) {
        a.run(500);
        b.run(500);
        EXPECT_EQ(a.list_builds(), b.list_builds()) << chunk;
      }
      EXPECT_GT(a.list_builds(), at_ckpt + 1);
      expect_same_state(a, b);
    }
  }
}

TEST(CheckpointDem, UnpreparedEngineIsPreparedByLoad) {
  const std::string path = ::testing::TempDir() + "dfmdem_dem_unprepared.ckpt";
  DemEngine a = settling_box(1);
  a.run(2000);
  save(a, path);
  DemEngine b;  // only what the scenario defines: materials, walls, settings
  b.materials = a.materials;
  b.walls = make_box({0, 0, 0}, {0.012, 0.012, 0.03}, 1);
  b.walls[5].velocity = {0, 0, -0.05};
  b.settings.threads = 1;
  BinaryReader r(path);
  load_engine(r, b);
  a.run(2000);
  b.run(2000);
  expect_same_state(a, b);
}

TEST(CheckpointDem, MismatchedWallsAreNamed) {
  const std::string path = ::testing::TempDir() + "dfmdem_dem_walls.ckpt";
  DemEngine a = settling_box(1);
  a.run(10);
  save(a, path);
  {
    DemEngine b = settling_box(1);
    b.walls.pop_back();
    const std::string e = dem_load_error(path, b);
    EXPECT_NE(e.find("6 walls, this engine 5"), std::string::npos) << e;
    EXPECT_NE(e.find(path), std::string::npos) << e;
  }
  {
    DemEngine b = settling_box(1);
    b.walls[2] = make_cylinder("ymin", {0.006, 0.006, 0}, {0, 0, 1}, 0.006, 1);
    const std::string e = dem_load_error(path, b);
    EXPECT_NE(e.find("'ymin' (plane, material 1) in the checkpoint has no match in this engine"), std::string::npos)
        << e;
    EXPECT_NE(e.find("'ymin' (cylinder, material 1)"), std::string::npos) << e;
  }
}

// An engine configured with the same walls in another order (a restart or a
// cached specimen sets them up in the container's order; S4's specimen has
// its platen last) takes the checkpoint's order and steps on bitwise.
TEST(CheckpointDem, WallsInAnotherOrderTakeTheCheckpointsOrder) {
  const std::string path = ::testing::TempDir() + "dfmdem_dem_wall_order.ckpt";
  DemEngine a = settling_box(1);
  a.run(2000);
  save(a, path);
  DemEngine b;
  b.materials = a.materials;
  b.walls = make_box({0, 0, 0}, {0.012, 0.012, 0.03}, 1);
  b.walls[5].velocity = {0, 0, -0.05};
  std::reverse(b.walls.begin(), b.walls.end());
  b.settings.threads = 1;
  BinaryReader r(path);
  load_engine(r, b);
  for (std::size_t k = 0; k < a.walls.size(); ++k) EXPECT_EQ(b.walls[k].name, a.walls[k].name) << k;
  a.run(2000);
  b.run(2000);
  expect_same_state(a, b);
}

TEST(CheckpointDem, MismatchedContactTableIsNamed) {
  const std::string path = ::testing::TempDir() + "dfmdem_dem_table.ckpt";
  DemEngine a = settling_box(1);
  a.run(10);
  save(a, path);
  {
    DemEngine b = settling_box(1);
    ContactParams p = b.contact_table()(0, 1);
    p.kn *= 2;  // an edit the original did not make
    b.contact_table().set(0, 1, p);
    const std::string e = dem_load_error(path, b);
    EXPECT_NE(e.find("materials 0 and 1 differ"), std::string::npos) << e;
  }
  {
    DemEngine b = settling_box(1);
    b.materials.push_back(b.materials[0]);
    b.prepare();
    const std::string e = dem_load_error(path, b);
    EXPECT_NE(e.find("4 contact-table entries, this engine 9"), std::string::npos) << e;
  }
}

// A "dem" section of the first format (no "dem.format", history only) or of
// an unknown one is refused with its format named.
TEST(CheckpointDem, OtherDemFormatsAreRefused) {
  const std::string path = ::testing::TempDir() + "dfmdem_dem_format.ckpt";
  {
    BinaryWriter w(path);
    w.begin_section("dem");
    w.begin_section("dem.settings");
    w.pod(1e-6);
    w.end_section();
    w.end_section();
    w.commit();
    DemEngine b = settling_box(1);
    const std::string e = dem_load_error(path, b);
    EXPECT_NE(e.find("format 1"), std::string::npos) << e;
    EXPECT_NE(e.find("reads format 4 only"), std::string::npos) << e;
    EXPECT_NE(e.find(path), std::string::npos) << e;
  }
  {
    BinaryWriter w(path);
    w.begin_section("dem");
    w.begin_section("dem.format");
    w.pod(std::uint32_t{5});
    w.end_section();
    w.end_section();
    w.commit();
    DemEngine b = settling_box(1);
    const std::string e = dem_load_error(path, b);
    EXPECT_NE(e.find("format 5"), std::string::npos) << e;
  }
}

// restore() refuses a state that would index out of range.
TEST(CheckpointDem, InconsistentRestartStateIsRefused) {
  DemEngine a = settling_box(1);
  a.run(100);
  DemRestartState s = a.restart_state();
  ASSERT_FALSE(s.pairs.j.empty());
  s.pairs.j[0] = static_cast<std::uint32_t>(s.build_ids.size());
  DemEngine b = settling_box(1);
  EXPECT_THROW(b.restore(s), std::invalid_argument);
  s = a.restart_state();
  s.wall_ft.pop_back();
  EXPECT_THROW(b.restore(s), std::invalid_argument);
  b.restore(a.restart_state());  // the consistent one is accepted
  EXPECT_EQ(b.list_builds(), a.list_builds());
}

}  // namespace
}  // namespace dfmdem
