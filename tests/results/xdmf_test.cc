// The XDMF sidecars: well-formed XML (checked by a small parser here), a temporal collection per
// part (grains, interface, liquid, fem) in results.xdmf and each part in a file of its own, and
// every HDF reference naming an existing dataset by relative path with its own dimensions.
#include "orchestrator/results/xdmf.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "tests/results/h5_read.h"
#include "tests/results/synthetic_run.h"
#include "tests/results/synthetic_run_3d.h"

namespace mushy::results::testing {
namespace {

struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;
  std::vector<std::unique_ptr<Element>> children;
  Element* parent = nullptr;

  std::vector<const Element*> find_all(const std::string& tag) const {
    std::vector<const Element*> out;
    for (const auto& c : children) {
      if (c->name == tag) out.push_back(c.get());
      const auto sub = c->find_all(tag);
      out.insert(out.end(), sub.begin(), sub.end());
    }
    return out;
  }
  const Element* child(const std::string& tag) const {
    for (const auto& c : children) {
      if (c->name == tag) return c.get();
    }
    return nullptr;
  }
};

// Enough XML for the sidecar: declarations, comments, elements, attributes in double quotes,
// text. Throws on anything malformed (unbalanced or mismatched tags, unquoted attributes).
std::unique_ptr<Element> parse_xml(const std::string& s) {
  auto root = std::make_unique<Element>();
  Element* cur = root.get();
  size_t i = 0;
  while (i < s.size()) {
    if (s[i] != '<') {
      const size_t end = s.find('<', i);
      cur->text += s.substr(i, end - i);
      i = end == std::string::npos ? s.size() : end;
      continue;
    }
    if (s.compare(i, 2, "<?") == 0 || s.compare(i, 2, "<!") == 0) {
      const size_t end = s.find('>', i);
      if (end == std::string::npos) throw std::runtime_error("unterminated declaration");
      i = end + 1;
      continue;
    }
    const size_t end = s.find('>', i);
    if (end == std::string::npos) throw std::runtime_error("unterminated tag");
    std::string tag = s.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.starts_with('/')) {
      if (cur == root.get() || tag.substr(1) != cur->name) {
        throw std::runtime_error("mismatched </" + tag.substr(1) + "> for <" + cur->name + ">");
      }
      cur = cur->parent;
      continue;
    }
    const bool self_closing = tag.ends_with('/');
    if (self_closing) tag.pop_back();
    std::istringstream in(tag);
    auto e = std::make_unique<Element>();
    in >> e->name;
    std::string rest((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t p = 0;
    while ((p = rest.find_first_not_of(" \t\n", p)) != std::string::npos) {
      const size_t eq = rest.find('=', p);
      if (eq == std::string::npos || eq + 1 >= rest.size() || rest[eq + 1] != '"') {
        throw std::runtime_error("bad attribute in <" + tag + ">");
      }
      const size_t close = rest.find('"', eq + 2);
      if (close == std::string::npos) throw std::runtime_error("unterminated attribute");
      e->attrs[rest.substr(p, eq - p)] = rest.substr(eq + 2, close - eq - 2);
      p = close + 1;
    }
    e->parent = cur;
    Element* raw = e.get();
    cur->children.push_back(std::move(e));
    if (!self_closing) cur = raw;
  }
  if (cur != root.get()) throw std::runtime_error("unclosed <" + cur->name + ">");
  return root;
}

std::vector<hsize_t> parse_dims(const std::string& s) {
  std::vector<hsize_t> d;
  std::istringstream in(s);
  for (hsize_t v; in >> v;) d.push_back(v);
  return d;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \n\t"), b = s.find_last_not_of(" \n\t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The parts' temporal collections of a domain, by name (grains, interface, liquid, fem).
std::map<std::string, const Element*> parts_of(const Element* doc) {
  std::map<std::string, const Element*> parts;
  for (const auto& c : doc->find_all("Domain").at(0)->children) {
    if (c->name == "Grid") parts[c->attrs.at("Name")] = c.get();
  }
  return parts;
}

// Per part, the Uniform grid of one frame (named like it, frame_NNNN), where the part has one.
std::map<std::string, const Element*> grids_at(const Element* doc, const std::string& frame) {
  std::map<std::string, const Element*> grids;
  for (const auto& [part, collection] : parts_of(doc)) {
    for (const auto& g : collection->children) {
      if (g->name == "Grid" && g->attrs.at("Name") == frame) grids[part] = g.get();
    }
  }
  return grids;
}

std::unique_ptr<Element> parse_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_xml(ss.str());
}

TEST(XmlParserTest, RejectsMismatchedTags) {
  EXPECT_THROW(parse_xml("<a><b></a></b>"), std::runtime_error);
  EXPECT_THROW(parse_xml("<a>"), std::runtime_error);
  EXPECT_NO_THROW(parse_xml("<?xml version=\"1.0\"?><a x=\"1\"><b/></a>"));
}

class XdmfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("xdmf");
    write_run(dir_ / "run.h5", run_);
    write_xdmf(dir_ / "run.h5", dir_ / "run.xdmf");
    std::ifstream in(dir_ / "run.xdmf");
    std::stringstream ss;
    ss << in.rdbuf();
    text_ = ss.str();
    doc_ = parse_xml(text_);
  }
  std::filesystem::path dir_;
  SyntheticRun run_;
  std::string text_;
  std::unique_ptr<Element> doc_;
};

TEST_F(XdmfTest, OneTemporalCollectionPerPartWithAGridPerStoredFrame) {
  const auto xdmf = doc_->find_all("Xdmf");
  ASSERT_EQ(xdmf.size(), 1u);
  const Element* domain = xdmf[0]->child("Domain");
  ASSERT_NE(domain, nullptr);
  ASSERT_EQ(domain->children.size(), 2u);  // grains and interface: no liquid, no meshes
  EXPECT_EQ(domain->children[0]->attrs.at("Name"), "grains");
  EXPECT_EQ(domain->children[1]->attrs.at("Name"), "interface");
  for (const auto& part : domain->children) {
    EXPECT_EQ(part->attrs.at("CollectionType"), "Temporal");
    ASSERT_EQ(part->children.size(), 3u);  // frames at increments 0, 3, 6
  }
  const int increments[] = {0, 3, 6};
  for (int i = 0; i < 3; ++i) {
    const std::string name = "frame_000" + std::to_string(i);
    auto grids = grids_at(doc_.get(), name);
    ASSERT_EQ(grids.count("grains"), 1u);
    ASSERT_EQ(grids.count("interface"), 1u);
    for (const auto& [part, grid] : grids) {
      EXPECT_EQ(grid->attrs.at("GridType"), "Uniform") << part;
      ASSERT_NE(grid->child("Time"), nullptr);
      EXPECT_NEAR(std::stod(grid->child("Time")->attrs.at("Value")), reduction(run_, increments[i]),
                  1e-12);
    }
    const Element* grains = grids["grains"];
    EXPECT_EQ(grains->child("Topology")->attrs.at("TopologyType"), "Polyvertex");
    EXPECT_EQ(grains->child("Topology")->attrs.at("NumberOfElements"), std::to_string(kGrains));
    EXPECT_EQ(grains->child("Geometry")->attrs.at("GeometryType"), "XY");
    std::map<std::string, std::string> attributes;
    for (const auto* a : grains->find_all("Attribute")) {
      attributes[a->attrs.at("Name")] = a->attrs.at("AttributeType");
    }
    EXPECT_EQ(attributes["sin_phi"], "Scalar");
    EXPECT_EQ(attributes["angle"], "Scalar");
    EXPECT_EQ(attributes["velocity"], "Vector");
    EXPECT_EQ(attributes["semi_axes"], "Vector");
    EXPECT_EQ(attributes["major_axis"], "Vector");
    EXPECT_EQ(attributes["glyph_scale"], "Vector");

    const Element* iface = grids["interface"]->child("Topology");
    EXPECT_EQ(iface->attrs.at("TopologyType"), "Polyline");
    EXPECT_EQ(iface->attrs.at("NodesPerElement"), std::to_string(kNodes + 1));
    const auto conn = parse_dims(iface->child("DataItem")->text);  // inline node indices
    ASSERT_EQ(conn.size(), size_t{kNodes + 1});
    EXPECT_EQ(conn.front(), 0u);
    EXPECT_EQ(conn.back(), 0u);  // closed
    EXPECT_EQ(conn[kNodes - 1], hsize_t{kNodes - 1});
  }
}

// Each part also in a file of its own, holding that part alone, so that a filter applied to the
// grains sees only grains; the all-in-one file is their concatenation.
TEST_F(XdmfTest, EachPartIsAlsoAFileOfItsOwn) {
  EXPECT_EQ(xdmf_part_path(dir_ / "run.xdmf", "grains"), dir_ / "run_grains.xdmf");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "run_liquid.xdmf"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "run_fem.xdmf"));
  const auto all = parts_of(doc_.get());
  for (const char* part : {"grains", "interface"}) {
    const auto doc = parse_file(dir_ / ("run_" + std::string(part) + ".xdmf"));
    const auto parts = parts_of(doc.get());
    ASSERT_EQ(parts.size(), 1u) << part;
    ASSERT_EQ(parts.count(part), 1u) << part;
    EXPECT_EQ(parts.at(part)->children.size(), all.at(part)->children.size()) << part;
    EXPECT_EQ(doc->find_all("DataItem").size(), all.at(part)->find_all("DataItem").size());
  }
  // A run cut back to one without a part loses that part's file when rewritten.
  std::ofstream(dir_ / "run_liquid.xdmf") << "stale";
  write_xdmf(dir_ / "run.h5", dir_ / "run.xdmf");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "run_liquid.xdmf"));
}

TEST_F(XdmfTest, EveryHdfReferenceIsRelativeAndMatchesTheDataset) {
  H5File f((dir_ / "run.h5").string());
  int hdf_items = 0;
  for (const auto* item : doc_->find_all("DataItem")) {
    if (item->attrs.at("Format") != "HDF") continue;
    ++hdf_items;
    const std::string ref = trim(item->text);
    const size_t colon = ref.find(':');
    ASSERT_NE(colon, std::string::npos) << ref;
    EXPECT_EQ(ref.substr(0, colon), "run.h5") << "the path must be the file name alone";
    const std::string path = ref.substr(colon + 1);
    ASSERT_TRUE(link_exists(f.id(), path)) << path;
    EXPECT_EQ(parse_dims(item->attrs.at("Dimensions")), dims_of(f.id(), path)) << path;
  }
  // Per frame: the grain positions, 8 attributes and the interface geometry.
  EXPECT_EQ(hdf_items, 3 * (1 + 8 + 1));
}

// The billet: no interface grid, a liquid grid of triangles over the grain centres.
class BilletXdmfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("xdmf_billet");
    run_.billet = true;
    write_run(dir_ / "run.h5", run_);
    write_xdmf(dir_ / "run.h5", dir_ / "run.xdmf");
    std::ifstream in(dir_ / "run.xdmf");
    std::stringstream ss;
    ss << in.rdbuf();
    doc_ = parse_xml(ss.str());
  }
  std::filesystem::path dir_;
  SyntheticRun run_;
  std::unique_ptr<Element> doc_;
};

TEST_F(BilletXdmfTest, EachFrameHasGrainsAndLiquidCellsButNoInterface) {
  EXPECT_EQ(parts_of(doc_.get()).count("interface"), 0u);
  ASSERT_EQ(parts_of(doc_.get()).at("liquid")->children.size(), 3u);
  for (const char* frame : {"frame_0000", "frame_0001", "frame_0002"}) {
    auto by_name = grids_at(doc_.get(), frame);
    EXPECT_EQ(by_name.count("interface"), 0u) << "no capsule, no interface polyline";
    ASSERT_EQ(by_name.count("grains"), 1u);
    ASSERT_EQ(by_name.count("liquid"), 1u);
    const Element* liquid = by_name["liquid"];
    const Element* topo = liquid->child("Topology");
    EXPECT_EQ(topo->attrs.at("TopologyType"), "Triangle");
    EXPECT_EQ(topo->attrs.at("NumberOfElements"), std::to_string(kLiquidCells));
    EXPECT_EQ(topo->attrs.at("NodesPerElement"), "3");
    const Element* conn = topo->child("DataItem");
    EXPECT_EQ(conn->attrs.at("NumberType"), "UInt");
    EXPECT_TRUE(trim(conn->text).ends_with("/liquid/cells")) << conn->text;
    // The triangles' corners are the grain centres: the same geometry as the grains.
    EXPECT_EQ(trim(liquid->child("Geometry")->child("DataItem")->text),
              trim(by_name["grains"]->child("Geometry")->child("DataItem")->text));
    std::map<std::string, const Element*> attributes;
    for (const auto* a : liquid->find_all("Attribute")) attributes[a->attrs.at("Name")] = a;
    for (const char* name : {"pressure", "solid_fraction", "status"}) {
      ASSERT_EQ(attributes.count(name), 1u) << name;
      EXPECT_EQ(attributes[name]->attrs.at("Center"), "Cell") << name;
      EXPECT_EQ(parse_dims(attributes[name]->child("DataItem")->attrs.at("Dimensions")),
                std::vector<hsize_t>{kLiquidCells})
          << name;
    }
    EXPECT_EQ(attributes["status"]->child("DataItem")->attrs.at("NumberType"), "UChar");
    EXPECT_EQ(attributes["status"]->child("DataItem")->attrs.at("Precision"), "1");
  }
}

TEST_F(BilletXdmfTest, EveryHdfReferenceNamesAnExistingDatasetOfItsShape) {
  H5File f((dir_ / "run.h5").string());
  int hdf_items = 0;
  for (const auto* item : doc_->find_all("DataItem")) {
    if (item->attrs.at("Format") != "HDF") continue;
    ++hdf_items;
    const std::string ref = trim(item->text);
    const std::string path = ref.substr(ref.find(':') + 1);
    ASSERT_TRUE(link_exists(f.id(), path)) << path;
    EXPECT_EQ(parse_dims(item->attrs.at("Dimensions")), dims_of(f.id(), path)) << path;
  }
  // Per frame: grains (position + 8 attributes), liquid (cells, position, 3 attributes).
  EXPECT_EQ(hdf_items, 3 * (9 + 5));
}

// A mesh backend: a second temporal collection "fem", one quadrilateral grid per stored mesh.
class FemXdmfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("xdmf_fem");
    run_.fem_mesh = true;  // meshes at 0, 3, 6; a remesh at 4
    write_run(dir_ / "run.h5", run_);
    write_xdmf(dir_ / "run.h5", dir_ / "run.xdmf");
    std::ifstream in(dir_ / "run.xdmf");
    std::stringstream ss;
    ss << in.rdbuf();
    doc_ = parse_xml(ss.str());
  }
  std::filesystem::path dir_;
  SyntheticRun run_;
  std::unique_ptr<Element> doc_;
};

TEST_F(FemXdmfTest, MeshesAreATemporalCollectionOfQuadrilateralsWithCellFields) {
  const Element* domain = doc_->find_all("Domain").at(0);
  auto collections = parts_of(doc_.get());
  ASSERT_EQ(collections.count("grains"), 1u);
  ASSERT_EQ(collections.count("fem"), 1u);
  EXPECT_EQ(domain->children.back()->attrs.at("Name"), "fem") << "the meshes come last";
  EXPECT_TRUE(std::filesystem::exists(dir_ / "run_fem.xdmf"));
  const Element* fem = collections["fem"];
  EXPECT_EQ(fem->attrs.at("CollectionType"), "Temporal");
  ASSERT_EQ(fem->children.size(), 3u);
  const int increments[] = {0, 3, 6};
  for (int i = 0; i < 3; ++i) {
    const int k = increments[i];
    const Element* grid = fem->children[i].get();
    SCOPED_TRACE(grid->attrs.at("Name"));
    EXPECT_EQ(grid->attrs.at("GridType"), "Uniform");
    EXPECT_NEAR(std::stod(grid->child("Time")->attrs.at("Value")), reduction(run_, k), 1e-12);
    const Element* topo = grid->child("Topology");
    EXPECT_EQ(topo->attrs.at("TopologyType"), "Quadrilateral");
    EXPECT_EQ(topo->attrs.at("NumberOfElements"), std::to_string(mesh(run_, k).cells_size() / 4));
    EXPECT_EQ(topo->attrs.at("NodesPerElement"), "4");
    EXPECT_EQ(topo->child("DataItem")->attrs.at("NumberType"), "UInt");
    EXPECT_EQ(grid->child("Geometry")->attrs.at("GeometryType"), "XY");
    std::map<std::string, const Element*> attributes;
    for (const auto* a : grid->find_all("Attribute")) attributes[a->attrs.at("Name")] = a;
    for (const char* name : {"effective_strain", "strain_rate", "flow_stress", "mean_stress"}) {
      ASSERT_EQ(attributes.count(name), 1u) << name;
      EXPECT_EQ(attributes[name]->attrs.at("Center"), "Cell") << name;
    }
  }
}

TEST_F(FemXdmfTest, EveryHdfReferenceNamesAnExistingDatasetOfItsShape) {
  H5File f((dir_ / "run.h5").string());
  int hdf_items = 0;
  for (const auto* item : doc_->find_all("DataItem")) {
    if (item->attrs.at("Format") != "HDF") continue;
    ++hdf_items;
    const std::string ref = trim(item->text);
    EXPECT_EQ(ref.substr(0, ref.find(':')), "run.h5");
    const std::string path = ref.substr(ref.find(':') + 1);
    ASSERT_TRUE(link_exists(f.id(), path)) << path;
    EXPECT_EQ(parse_dims(item->attrs.at("Dimensions")), dims_of(f.id(), path)) << path;
  }
  // Frames as without meshes; per mesh: cells, coords and 4 fields.
  EXPECT_EQ(hdf_items, 3 * (1 + 8 + 1) + 3 * (2 + 4));
}

// ------------------------------------------------------------------ an axisymmetric (3D) run

class Xdmf3dTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("xdmf3d");
    write_run_3d(dir_ / "run.h5");
    write_xdmf(dir_ / "run.h5", dir_ / "run.xdmf");
    std::ifstream in(dir_ / "run.xdmf");
    std::stringstream ss;
    ss << in.rdbuf();
    doc_ = parse_xml(ss.str());
  }
  // The frames' names, in order (the grains' grids).
  std::vector<std::string> frames() const {
    std::vector<std::string> out;
    for (const auto& c : parts_of(doc_.get()).at("grains")->children) {
      if (c->name == "Grid") out.push_back(c->attrs.at("Name"));
    }
    return out;
  }
  std::map<std::string, const Element*> grids(const std::string& frame) const {
    return grids_at(doc_.get(), frame);
  }
  std::filesystem::path dir_;
  std::unique_ptr<Element> doc_;
};

TEST_F(Xdmf3dTest, GrainsArePolyvertexOnXyzWithTheGlyphAttributes) {
  const auto fs = frames();
  ASSERT_EQ(fs.size(), 3u);
  const char* names[] = {"frame_0000", "frame_0001", "frame_0002"};
  for (size_t i = 0; i < fs.size(); ++i) {
    SCOPED_TRACE(names[i]);
    const std::string base = std::string("run.h5:/frames/") + names[i] + "/";
    auto g = grids(fs[i]);
    ASSERT_EQ(g.count("grains"), 1u);
    const Element* grains = g["grains"];
    EXPECT_EQ(grains->child("Topology")->attrs.at("TopologyType"), "Polyvertex");
    EXPECT_EQ(grains->child("Topology")->attrs.at("NumberOfElements"), std::to_string(kGrains3d));
    const Element* geometry = grains->child("Geometry");
    EXPECT_EQ(geometry->attrs.at("GeometryType"), "XYZ");
    EXPECT_EQ(trim(geometry->child("DataItem")->text), base + "position");
    EXPECT_EQ(parse_dims(geometry->child("DataItem")->attrs.at("Dimensions")),
              (std::vector<hsize_t>{kGrains3d, 3}));
    std::map<std::string, const Element*> a;
    for (const auto* at : grains->find_all("Attribute")) a[at->attrs.at("Name")] = at;
    const struct {
      const char* name;
      const char* type;
      std::vector<hsize_t> dims;
    } expected[] = {
        {"axis", "Vector", {kGrains3d, 3}},        {"quaternion", "Matrix", {kGrains3d, 4}},
        {"sin_phi", "Scalar", {kGrains3d}},        {"semi_axes", "Vector", {kGrains3d, 2}},
        {"glyph_scale", "Vector", {kGrains3d, 3}}, {"velocity", "Vector", {kGrains3d, 3}},
        {"omega", "Vector", {kGrains3d, 3}},       {"force", "Vector", {kGrains3d, 3}}};
    for (const auto& e : expected) {
      ASSERT_EQ(a.count(e.name), 1u) << e.name;
      EXPECT_EQ(a[e.name]->attrs.at("AttributeType"), e.type) << e.name;
      EXPECT_EQ(a[e.name]->attrs.at("Center"), "Node") << e.name;
      const Element* item = a[e.name]->child("DataItem");
      EXPECT_EQ(trim(item->text), base + e.name);
      EXPECT_EQ(parse_dims(item->attrs.at("Dimensions")), e.dims) << e.name;
    }
    EXPECT_EQ(a.count("angle"), 0u);
    EXPECT_EQ(a.count("major_axis"), 0u);
    // The interface: the section through the axis, placed in the plane y = 0.
    ASSERT_EQ(g.count("interface"), 1u);
    EXPECT_EQ(g["interface"]->child("Geometry")->attrs.at("GeometryType"), "XYZ");
    EXPECT_EQ(trim(g["interface"]->child("Geometry")->child("DataItem")->text),
              base + "interface_xyz");
    // Tetrahedra at increment 3 (frame_0002) only.
    EXPECT_EQ(g.count("liquid"), i == 2 ? 1u : 0u);
  }
  const Element* liquid = grids(fs[2])["liquid"];
  const Element* topology = liquid->child("Topology");
  EXPECT_EQ(topology->attrs.at("TopologyType"), "Tetrahedron");
  EXPECT_EQ(topology->attrs.at("NodesPerElement"), "4");
  EXPECT_EQ(topology->attrs.at("NumberOfElements"), std::to_string(kTets));
  EXPECT_EQ(trim(topology->child("DataItem")->text), "run.h5:/frames/frame_0002/liquid/cells");
  EXPECT_EQ(liquid->child("Geometry")->attrs.at("GeometryType"), "XYZ");
  EXPECT_EQ(trim(liquid->child("Geometry")->child("DataItem")->text),
            "run.h5:/frames/frame_0002/position");
  std::set<std::string> cell_attributes;
  for (const auto* at : liquid->find_all("Attribute")) {
    EXPECT_EQ(at->attrs.at("Center"), "Cell");
    cell_attributes.insert(at->attrs.at("Name"));
  }
  EXPECT_EQ(cell_attributes, (std::set<std::string>{"pressure", "solid_fraction", "status"}));
}

TEST_F(Xdmf3dTest, EveryHdfReferenceNamesAnExistingDatasetOfItsShape) {
  H5File f((dir_ / "run.h5").string());
  int hdf_items = 0;
  for (const auto* item : doc_->find_all("DataItem")) {
    if (item->attrs.at("Format") != "HDF") continue;
    ++hdf_items;
    const std::string ref = trim(item->text);
    EXPECT_EQ(ref.substr(0, ref.find(':')), "run.h5");
    const std::string path = ref.substr(ref.find(':') + 1);
    ASSERT_TRUE(link_exists(f.id(), path)) << path;
    EXPECT_EQ(parse_dims(item->attrs.at("Dimensions")), dims_of(f.id(), path)) << path;
  }
  // Per frame: position, 8 grain attributes, the interface; frame_0002's liquid: cells,
  // position, 3 cell fields; two meshes (increments 0 and 3) of cells, coords and 4 fields.
  EXPECT_EQ(hdf_items, 3 * (1 + 8 + 1) + (2 + 3) + 2 * (2 + 4));
}

TEST_F(XdmfTest, NoFemCollectionWithoutMeshes) {
  for (const auto* grid : doc_->find_all("Grid")) EXPECT_NE(grid->attrs.at("Name"), "fem");
}

}  // namespace
}  // namespace mushy::results::testing
