// The engine's checkpoint file: a fresh engine restored from it continues bit-identically, and
// a file that is not a checkpoint of this run is refused with the reason.
#include "dem_service/state/state_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>

#include "dem_service/common/checkpoint_clock.h"
#include "engine_fixture.h"

namespace mushy::dem {
namespace {

using testing::box;
namespace fs = std::filesystem;

EngineParams run_params(std::uint32_t count = 40) {
  EngineParams p = testing::thesis_params();
  p.count = count;
  p.solid_fraction = 0.75;
  p.aspect_ratio = 2.0;
  p.safety = 0.3;
  p.laws.normal_damping_ratio = p.laws.tangential_damping_ratio = 0.3;
  p.liquid = LiquidKind::kDrag;
  p.packing_stages = 4;
  return p;
}

// A square cavity of side 3 mm squeezed to height h at constant area, as the FEM's would be.
std::vector<Vec2> squeezed(double h) {
  const double side = 3e-3;
  return box(side * side / h, h);
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "mushy_dem_state_file_test";
  fs::create_directories(dir);
  return dir / name;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// An engine packed and advanced by one increment.
std::unique_ptr<Engine> first_increment() {
  auto e = std::make_unique<Engine>(run_params());
  e->pack(box(3e-3, 3e-3));
  e->advance(squeezed(2.85e-3), 5e-3);
  return e;
}

// Its checkpoint, written once for the tests that need only a file (packing is the slow part).
const fs::path& first_increment_file() {
  static const fs::path path = [] {
    const fs::path p = scratch("first_increment.state");
    first_increment()->save_file(p.string());
    return p;
  }();
  return path;
}

void expect_same_particles(const Particles& a, const Particles& b) {
  auto fa = a.fields();
  auto fb = b.fields();
  for (std::size_t k = 0; k < fa.size(); ++k) EXPECT_EQ(*fa[k], *fb[k]) << "field " << k;
}

void expect_same_stats(const IncrementStats& a, const IncrementStats& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.time_step, b.time_step);
  EXPECT_EQ(a.max_overlap, b.max_overlap);
  EXPECT_EQ(a.mean_wall_force, b.mean_wall_force);
  EXPECT_EQ(a.segment_force, b.segment_force);
  EXPECT_EQ(a.dissipated, b.dissipated);
  EXPECT_EQ(a.geometry.failures, b.geometry.failures);
  EXPECT_EQ(a.geometry.evaluations, b.geometry.evaluations);
  EXPECT_EQ(a.drag_guard_hits, b.drag_guard_hits);
}

void expect_same_measures(const Measures2D& a, const Measures2D& b) {
  EXPECT_EQ(a.alignment, b.alignment);
  EXPECT_EQ(a.kinetic_energy, b.kinetic_energy);
  EXPECT_EQ(a.elastic_energy, b.elastic_energy);
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.wall_contacts, b.wall_contacts);
  EXPECT_EQ(a.max_overlap, b.max_overlap);
  EXPECT_EQ(a.mean_overlap, b.mean_overlap);
  EXPECT_EQ(a.interface_force, b.interface_force);
  EXPECT_EQ(a.cavity_area, b.cavity_area);
  // Bit for bit: an empty grid cell's alignment is NaN.
  ASSERT_EQ(a.grid.alignment.size(), b.grid.alignment.size());
  EXPECT_EQ(std::memcmp(a.grid.alignment.data(), b.grid.alignment.data(),
                        a.grid.alignment.size() * sizeof(double)),
            0);
}

TEST(StateFile, AFreshEngineRestoredFromTheFileContinuesBitIdentically) {
  const std::unique_ptr<Engine> run = first_increment();
  Engine& original = *run;
  const fs::path path = scratch("continue.state");
  original.save_file(path.string());
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));  // written aside, then renamed

  Engine restored(run_params());
  restored.restore_file(path.string());
  expect_same_particles(original.particles(), restored.particles());
  expect_same_measures(original.measure(), restored.measure());
  EXPECT_EQ(restored.time(), original.time());
  EXPECT_EQ(restored.time_step(), original.time_step());
  EXPECT_EQ(restored.critical_time_step(), original.critical_time_step());
  EXPECT_EQ(restored.minor_semi_axis(), original.minor_semi_axis());
  EXPECT_EQ(restored.neighbour_builds(), original.neighbour_builds());

  const std::vector<double> x1 = original.particles().x;
  for (const double h : {2.7e-3, 2.55e-3}) {
    const IncrementStats a = original.advance(squeezed(h), 5e-3);
    const IncrementStats b = restored.advance(squeezed(h), 5e-3);
    expect_same_stats(a, b);
    expect_same_particles(original.particles(), restored.particles());
    expect_same_measures(original.measure(), restored.measure());
    EXPECT_EQ(restored.time(), original.time());
    EXPECT_EQ(restored.neighbour_builds(), original.neighbour_builds());
    EXPECT_EQ(restored.wall().nodes(), original.wall().nodes());
    EXPECT_GT(a.steps, 100u);
    EXPECT_GT(a.mean_wall_force, 0.0);  // the grains press on the walls
  }
  // The comparison had something to compare: the grains moved, and the walls hold contact
  // history that the restore had to carry.
  EXPECT_NE(original.particles().x, x1);
  EXPECT_GT(original.measure().contacts, 0u);
}

// Restoring into an engine that has state already (implicit coupling's redo from a file)
// replaces all of it.
TEST(StateFile, RestoringOverAnAdvancedEngineGoesBackToTheFile) {
  Engine e(run_params());
  const fs::path& path = first_increment_file();
  e.restore_file(path.string());
  const double t1 = e.time();
  const IncrementStats a = e.advance(squeezed(2.7e-3), 5e-3);
  const Particles after = e.particles();
  e.restore_file(path.string());
  EXPECT_EQ(e.time(), t1);
  const IncrementStats b = e.advance(squeezed(2.7e-3), 5e-3);
  expect_same_stats(a, b);
  expect_same_particles(after, e.particles());
}

void expect_refused(Engine& e, const fs::path& path, const std::string& reason) {
  const Particles before = e.particles();
  try {
    e.restore_file(path.string());
    ADD_FAILURE() << path << " was accepted";
  } catch (const std::invalid_argument& x) {
    const std::string m = x.what();
    EXPECT_NE(m.find(path.string()), std::string::npos) << m;
    EXPECT_NE(m.find(reason), std::string::npos) << m;
  }
  expect_same_particles(before, e.particles());  // left as it was
}

TEST(StateFile, BadFilesAreRefusedWithTheReason) {
  const fs::path& good = first_increment_file();
  const std::string bytes = slurp(good);
  Engine e(run_params());
  e.restore_file(good.string());

  const fs::path truncated = scratch("truncated.state");
  spit(truncated, bytes.substr(0, bytes.size() / 2));
  expect_refused(e, truncated, "truncated");

  const fs::path magic = scratch("magic.state");
  spit(magic, "X" + bytes.substr(1));
  expect_refused(e, magic, "magic");

  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  const fs::path corrupted = scratch("corrupted.state");
  spit(corrupted, flipped);
  expect_refused(e, corrupted, "checksum");

  std::string later = bytes;
  later[8] = 99;  // the format version's low byte
  const fs::path version = scratch("version.state");
  spit(version, later);
  expect_refused(e, version, "format version 99");

  expect_refused(e, scratch("never-written.state"), "cannot open");

  // Another run: one more grain, or another stiffness.
  Engine more(run_params(41));
  expect_refused(more, good, "grains.count = 40, but this engine has grains.count = 41");
  EngineParams stiffer = run_params();
  stiffer.laws.normal_stiffness *= 2;
  Engine other(stiffer);
  expect_refused(other, good, "contact.normal_stiffness");
}

// The message of reading `path`, which must be refused; it must be ASCII (no raw bytes of the
// file in it, which could be invalid UTF-8).
std::string refusal(const fs::path& path) {
  try {
    StateFile::read(path.string());
  } catch (const std::invalid_argument& x) {
    const std::string m = x.what();
    for (const unsigned char c : m) EXPECT_LT(c, 0x80) << "a raw byte in: " << m;
    return m;
  }
  ADD_FAILURE() << "accepted " << path;
  return "";
}

// Issue 17: /dev/zero was read whole (bad_alloc). A device, a file of noise, or a header
// announcing more than the file holds is refused after its first bytes.
TEST(StateFile, EndlessOrRandomBytesAreRefusedWithoutReadingThemWhole) {
  EXPECT_NE(refusal("/dev/zero").find("not a mushy DEM state file"), std::string::npos);
  std::string noise(1 << 16, '\0');
  std::uint64_t x = 88172645463325252ull;
  for (char& c : noise) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    c = static_cast<char>(x);
  }
  const fs::path random = scratch("random.state");
  spit(random, noise);
  EXPECT_NE(refusal(random).find("not a mushy DEM state file"), std::string::npos);
  // The magic and version right, then a size of noise: 2^63 payload bytes announced.
  std::string header = "MUSHYDEM";
  const std::uint32_t version = kStateFileVersion;
  const std::uint64_t huge = std::uint64_t{1} << 63;
  header.append(reinterpret_cast<const char*>(&version), sizeof version);
  header.append(reinterpret_cast<const char*>(&huge), sizeof huge);
  const fs::path liar = scratch("liar.state");
  spit(liar, header + noise);
  const std::string m = refusal(liar);
  EXPECT_NE(m.find("the header announces 9223372036854775808 payload bytes, the file holds " +
                   std::to_string(noise.size() - 8)),
            std::string::npos)
      << m;
  // Section names of raw bytes (sound framing) are shown escaped.
  StateWriter w;
  w.begin_section("\xff\xfe\x01");
  w.end_section();
  const fs::path odd = scratch("odd.state");
  w.write_file(odd.string());
  Engine e(run_params());
  try {
    e.restore_file(odd.string());
    ADD_FAILURE() << "restored " << odd;
  } catch (const std::invalid_argument& x) {
    EXPECT_NE(std::string(x.what()).find("\\xff\\xfe\\x01"), std::string::npos) << x.what();
  }
}

// A file whose framing is sound (size, checksum) but whose engine section ends early: the
// reader names the field it could not read.
TEST(StateFile, AShortSectionNamesTheMissingField) {
  StateWriter w;
  w.begin_section("engine");
  w.put_u64(1);
  w.end_section();
  const fs::path path = scratch("short.state");
  w.write_file(path.string());
  Engine e(run_params());
  expect_refused(e, path, "the parameter count claims 1 elements");

  StateWriter one;
  one.begin_section("engine");
  one.put_u64(1);
  one.put_string("");
  one.put_string("");
  one.end_section();
  one.write_file(path.string());
  expect_refused(e, path, "it lists 1 parameters");

  StateWriter none;
  none.begin_section("something else");
  none.end_section();
  none.write_file(path.string());
  expect_refused(e, path, "has no section 'engine'");
}

TEST(StateFile, ReaderChecksLengthsAgainstTheSection) {
  StateWriter w;
  w.begin_section("s");
  w.put_doubles({1.0, 2.0, 3.0});
  w.put_string("abc");
  w.put_bool(true);
  w.end_section();
  const StateFile f = StateFile::parse(w.bytes(), "memory");
  StateReader r = f.section("s");
  EXPECT_THROW(r.get_doubles("three", 2), std::invalid_argument);  // not the size wanted
  StateReader ok = f.section("s");
  EXPECT_EQ(ok.get_doubles("three", 3), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(ok.get_string("abc"), "abc");
  EXPECT_TRUE(ok.get_bool("flag"));
  ok.expect_end();
  EXPECT_THROW(ok.get_f64("past the end"), std::invalid_argument);
  // A length that claims more than the section holds.
  StateWriter liar;
  liar.begin_section("s");
  liar.put_u64(1000);
  liar.end_section();
  StateReader l = StateFile::parse(liar.bytes(), "memory").section("s");
  EXPECT_THROW(l.get_doubles("many"), std::invalid_argument);
}

// The clock both engines restore: a step over the critical one, a non-positive semi-axis, or a
// time or energy that is not finite is refused with the values; a good clock passes.
TEST(StateFile, ARestoredClockMustKeepTheStepBelowTheCriticalOne) {
  StateWriter w;
  w.begin_section("engine");
  w.end_section();
  const StateFile f = StateFile::parse(w.bytes(), "memory");
  const auto refusal = [&](const CheckpointClock& c) -> std::string {
    StateReader r = f.section("engine");
    try {
      check_clock(r, c);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(refusal({1.0, 1e-6, 2e-6, 1e-4, std::nullopt}), "");
  EXPECT_EQ(refusal({1.0, 1e-6, 2e-6, 1e-4, 0.5}), "");
  const std::string over = refusal({1.0, 3e-6, 2e-6, 1e-4, std::nullopt});
  EXPECT_NE(over.find("time_step = 3e-06, critical_time_step = 2e-06"), std::string::npos) << over;
  EXPECT_NE(over.find("section engine"), std::string::npos) << over;
  EXPECT_EQ(over.find("and energy"), std::string::npos) << over;
  EXPECT_NE(refusal({1.0, 0.0, 2e-6, 1e-4, std::nullopt}), "");
  EXPECT_NE(refusal({1.0, 1e-6, 2e-6, 0.0, std::nullopt}), "");
  EXPECT_NE(refusal({std::nan(""), 1e-6, 2e-6, 1e-4, std::nullopt}), "");
  const std::string energy =
      refusal({1.0, 1e-6, 2e-6, 1e-4, std::numeric_limits<double>::infinity()});
  EXPECT_NE(energy.find("dissipated = inf"), std::string::npos) << energy;
}

// A 2D billet of discs with liquid cells (the kept triangulation, flips, pressure history).
EngineParams billet_params(LiquidKind liquid) {
  EngineParams p = run_params(60);
  p.scene = SceneKind::kBillet;
  p.shape = GrainShape::kDisc;
  p.aspect_ratio = 1.0;
  p.solid_fraction = 0.65;
  p.liquid = liquid;
  p.bulk_modulus = 1e9;
  return p;
}

// What the next steps of a billet depend on and show: the grains, the cells and their
// pressures, the loads, the counters.
struct BilletRecord {
  Particles grains;
  liquid::CellMesh<Vec2, 3> cells;
  std::vector<double> pressure_force;
  std::uint64_t flips = 0, relocated = 0, updates = 0, rebuilds = 0;
  double liquid_volume = 0.0, reference_volume = 0.0;
  IncrementStats stats;
};

BilletRecord record(const Engine& e, const IncrementStats& s) {
  const liquid::LiquidCells2D& c = *e.liquid_cells();
  BilletRecord r{e.particles(),
                 c.cells(),
                 {},
                 c.stats().flips_total,
                 c.stats().relocated_total,
                 c.stats().updates,
                 c.stats().rebuilds,
                 c.totals().liquid_volume,
                 c.totals().reference_volume,
                 s};
  for (const Vec2 f : c.loads().pressure_force)
    r.pressure_force.insert(r.pressure_force.end(), {f.x, f.y});
  return r;
}

void expect_same(const BilletRecord& a, const BilletRecord& b) {
  expect_same_particles(a.grains, b.grains);
  expect_same_stats(a.stats, b.stats);
  EXPECT_EQ(a.cells.vertices, b.cells.vertices);  // the same cells in the same order
  EXPECT_EQ(a.cells.neighbours, b.cells.neighbours);
  EXPECT_EQ(a.cells.previous, b.cells.previous);
  EXPECT_EQ(a.cells.pressure, b.cells.pressure);
  EXPECT_EQ(a.cells.volume_strain, b.cells.volume_strain);
  EXPECT_EQ(a.pressure_force, b.pressure_force);
  EXPECT_EQ(a.flips, b.flips);
  EXPECT_EQ(a.relocated, b.relocated);
  EXPECT_EQ(a.updates, b.updates);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(a.liquid_volume, b.liquid_volume);
  EXPECT_EQ(a.reference_volume, b.reference_volume);
}

// Advanced k increments, saved (in memory and to a file), advanced n more; then the saved state
// (restored in place, and into a fresh engine) advanced the same n: identical bytes. The
// continuation flips cells, so the restored triangulation had to keep CGAL's storage order.
void expect_billet_resumes(LiquidKind liquid) {
  const EngineParams p = billet_params(liquid);
  Engine original(p);
  original.pack(box(2e-3, 2e-3));
  const double lo = original.dies().lower(), hi = original.dies().upper(), gap = hi - lo;
  int k = 0;
  const auto next = [&](Engine& e, int i) {
    return e.advance_dies(lo, hi - 0.02 * (i + 1) * gap, 2e-3);
  };
  for (; k < 2; ++k) next(original, k);
  // One file per test: ctest runs the two liquid models' tests at once.
  const fs::path path = scratch(
      std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".state");
  original.save_file(path.string());
  const Engine::State saved = original.save();
  const std::uint64_t flips_at_save = original.liquid_cells()->stats().flips_total;
  std::vector<BilletRecord> uninterrupted;
  for (int i = k; i < k + 3; ++i) {
    const IncrementStats s = next(original, i);
    uninterrupted.push_back(record(original, s));
  }
  EXPECT_GT(original.liquid_cells()->stats().flips_total, flips_at_save) << "nothing flipped";
  EXPECT_GT(std::abs(uninterrupted.back().cells.pressure[0]) +
                *std::max_element(uninterrupted.back().cells.pressure.begin(),
                                  uninterrupted.back().cells.pressure.end()),
            0.0);

  // Saving did not change the run: one that never saved is the same.
  Engine unsaved(p);
  unsaved.pack(box(2e-3, 2e-3));
  for (int i = 0; i < k + 3; ++i) {
    const IncrementStats s = next(unsaved, i);
    if (i < k) continue;
    SCOPED_TRACE("never saved, increment " + std::to_string(i));
    expect_same(uninterrupted[static_cast<std::size_t>(i - k)], record(unsaved, s));
  }

  Engine from_file(p);
  from_file.restore_file(path.string());
  for (int i = k; i < k + 3; ++i) {
    const IncrementStats s = next(from_file, i);
    SCOPED_TRACE("from the file, increment " + std::to_string(i));
    expect_same(uninterrupted[static_cast<std::size_t>(i - k)], record(from_file, s));
  }
  original.restore(saved);
  for (int i = k; i < k + 3; ++i) {
    const IncrementStats s = next(original, i);
    SCOPED_TRACE("from memory, increment " + std::to_string(i));
    expect_same(uninterrupted[static_cast<std::size_t>(i - k)], record(original, s));
  }
}

TEST(StateFile, ABilletWithLiquidCellsResumesBitIdentically) {
  expect_billet_resumes(LiquidKind::kCells);
}

TEST(StateFile, ABilletWithVolumeConstancyCellsResumesBitIdentically) {
  expect_billet_resumes(LiquidKind::kCellsVolume);
}

// A state file of one liquid model is refused by a run of another, naming the key.
TEST(StateFile, LiquidCellsAndOtherLiquidModelsDoNotMix) {
  Engine cells(billet_params(LiquidKind::kCells));
  cells.pack(box(2e-3, 2e-3));
  const fs::path path = scratch("cells.state");
  cells.save_file(path.string());
  Engine volume(billet_params(LiquidKind::kCellsVolume)), drag(billet_params(LiquidKind::kDrag));
  volume.pack(box(2e-3, 2e-3));
  drag.pack(box(2e-3, 2e-3));
  expect_refused(volume, path,
                 "written with liquid.model = cells, but this engine has "
                 "liquid.model = cells-volume");
  expect_refused(drag, path, "liquid.model = cells");
  const fs::path drag_path = scratch("drag.state");
  drag.save_file(drag_path.string());
  expect_refused(cells, drag_path, "liquid.model = drag");
  // Another cell parameter: named too.
  EngineParams steeper = billet_params(LiquidKind::kCells);
  steeper.min_angle = 12.0;
  Engine other(steeper);
  other.pack(box(2e-3, 2e-3));
  expect_refused(other, path, "liquid.min_angle");
}

}  // namespace
}  // namespace mushy::dem
