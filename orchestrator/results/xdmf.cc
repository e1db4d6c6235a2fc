#include "orchestrator/results/xdmf.h"

#include <fstream>
#include <span>
#include <sstream>
#include <stdexcept>

#include "orchestrator/results/impl/results_file.h"

namespace mushy::results {
namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string dims_text(const std::vector<hsize_t>& dims) {
  std::string s;
  for (size_t i = 0; i < dims.size(); ++i) s += (i ? " " : "") + std::to_string(dims[i]);
  return s;
}

// A DataItem pointing into the .h5 by file name (relative), with the dataset's own shape.
// number_type and precision as XDMF names them: Float 8, UInt 4, UChar 1.
void hdf_item(std::ostream& out, const std::string& indent, const std::string& file,
              const std::string& path, const std::vector<hsize_t>& dims,
              const char* number_type = "Float", int precision = 8) {
  out << indent << "<DataItem Dimensions=\"" << dims_text(dims) << "\" NumberType=\"" << number_type
      << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << xml_escape(file) << ':' << path
      << "</DataItem>\n";
}

// One Uniform grid per FEM mesh: the modelled half as stored, quadrilaterals with the cell
// fields. Mirroring is left to ParaView (Reflect): an XDMF function over hyperslabs is not read
// reliably by its readers.
void fem_grid(std::ostream& out, const internal::ResultsFile& f, const std::string& file,
              const std::string& name) {
  const std::string base = "/fem/" + name;
  const auto cells = internal::dataset_dims(f.id(), base + "/cells");
  out << "      <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << f.number_attribute(base, "reduction") << "\"/>\n"
      << "        <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"" << cells.at(0)
      << "\" NodesPerElement=\"4\">\n";
  hdf_item(out, "          ", file, base + "/cells", cells, "UInt", 4);
  out << "        </Topology>\n"
      << "        <Geometry GeometryType=\"XY\">\n";
  hdf_item(out, "          ", file, base + "/coords",
           internal::dataset_dims(f.id(), base + "/coords"));
  out << "        </Geometry>\n";
  for (const char* field : {"effective_strain", "strain_rate", "flow_stress", "mean_stress"}) {
    const std::string path = base + "/" + field;
    out << "        <Attribute Name=\"" << field
        << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
    hdf_item(out, "          ", file, path, internal::dataset_dims(f.id(), path));
    out << "        </Attribute>\n";
  }
  out << "      </Grid>\n";
}

// What every frame grid needs: its HDF base, reduction, grain and interface node counts.
struct FrameInfo {
  std::string name, base;
  double reduction = 0;
  hsize_t n = 0, m = 0;
  std::vector<hsize_t> pos;
  bool three_d = false;
};

FrameInfo frame_info(const internal::ResultsFile& f, const std::string& name) {
  FrameInfo i;
  i.name = name;
  i.base = "/frames/" + name;
  i.reduction = f.number_attribute(i.base, "reduction");
  i.pos = internal::dataset_dims(f.id(), i.base + "/position");
  i.n = i.pos.at(0);
  // Axisymmetric frames (attribute dimension 3): x, y, z grain centres, tetrahedra, and the
  // interface drawn from interface_xyz (the whole section through the axis, for display).
  i.three_d = f.number_attribute(i.base, "dimension") == 3;
  i.m =
      internal::dataset_dims(f.id(), i.base + (i.three_d ? "/interface_xyz" : "/interface")).at(0);
  return i;
}

void grid_head(std::ostream& out, const FrameInfo& fr) {
  out << "      <Grid Name=\"" << fr.name << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << fr.reduction << "\"/>\n";
}

void grains_grid(std::ostream& out, const internal::ResultsFile& f, const std::string& file,
                 const FrameInfo& fr) {
  grid_head(out, fr);
  // One vertex cell per grain, listed (inline): without the list the reader makes no cells, and
  // cell filters (Threshold by sin_phi, Extract Selection) would see none.
  out << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << fr.n
      << "\" NodesPerElement=\"1\">\n"
      << "          <DataItem Dimensions=\"" << fr.n << "\" NumberType=\"UInt\" Format=\"XML\">";
  for (hsize_t i = 0; i < fr.n; ++i) out << (i ? " " : "") << i;
  out << "</DataItem>\n"
      << "        </Topology>\n"
      << "        <Geometry GeometryType=\"" << (fr.three_d ? "XYZ" : "XY") << "\">\n";
  hdf_item(out, "          ", file, fr.base + "/position", fr.pos);
  out << "        </Geometry>\n";
  struct GrainAttribute {
    const char* name;
    const char* type;
  };
  // Oriented glyphs: the glyph's x turned onto major_axis (2D) or axis (3D), scaled by the
  // components of glyph_scale (2a, 2b, 2b); the quaternion as a 4-component "Matrix".
  static constexpr GrainAttribute attributes_2d[] = {
      {"sin_phi", "Scalar"},    {"angle", "Scalar"},      {"omega", "Scalar"},
      {"velocity", "Vector"},   {"force", "Vector"},      {"semi_axes", "Vector"},
      {"major_axis", "Vector"}, {"glyph_scale", "Vector"}};
  static constexpr GrainAttribute attributes_3d[] = {
      {"sin_phi", "Scalar"},   {"axis", "Vector"},        {"quaternion", "Matrix"},
      {"semi_axes", "Vector"}, {"glyph_scale", "Vector"}, {"velocity", "Vector"},
      {"omega", "Vector"},     {"force", "Vector"}};
  const auto attributes = fr.three_d ? std::span<const GrainAttribute>(attributes_3d)
                                     : std::span<const GrainAttribute>(attributes_2d);
  for (const auto& a : attributes) {
    const std::string path = fr.base + "/" + a.name;
    if (!internal::exists(f.id(), path)) continue;  // glyph_scale: 2D files before it
    out << "        <Attribute Name=\"" << a.name << "\" AttributeType=\"" << a.type
        << "\" Center=\"Node\">\n";
    hdf_item(out, "          ", file, path, internal::dataset_dims(f.id(), path));
    out << "        </Attribute>\n";
  }
  out << "      </Grid>\n";
}

// Every liquid cell, exterior and holes included: status tells them apart (threshold status
// 0..1 for the liquid itself).
void liquid_grid(std::ostream& out, const internal::ResultsFile& f, const std::string& file,
                 const FrameInfo& fr) {
  const std::string cells = fr.base + "/liquid/cells";
  const auto dims = internal::dataset_dims(f.id(), cells);
  grid_head(out, fr);
  out << "        <Topology TopologyType=\"" << (fr.three_d ? "Tetrahedron" : "Triangle")
      << "\" NumberOfElements=\"" << dims.at(0) << "\" NodesPerElement=\"" << (fr.three_d ? 4 : 3)
      << "\">\n";
  hdf_item(out, "          ", file, cells, dims, "UInt", 4);
  out << "        </Topology>\n"
      << "        <Geometry GeometryType=\"" << (fr.three_d ? "XYZ" : "XY") << "\">\n";
  hdf_item(out, "          ", file, fr.base + "/position", fr.pos);
  out << "        </Geometry>\n";
  const struct {
    const char* name;
    const char* number_type;
    int precision;
  } cell_attributes[] = {
      {"pressure", "Float", 8}, {"solid_fraction", "Float", 8}, {"status", "UChar", 1}};
  for (const auto& a : cell_attributes) {
    const std::string path = fr.base + "/liquid/" + a.name;
    out << "        <Attribute Name=\"" << a.name
        << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
    hdf_item(out, "          ", file, path, internal::dataset_dims(f.id(), path), a.number_type,
             a.precision);
    out << "        </Attribute>\n";
  }
  out << "      </Grid>\n";
}

// One closed polyline through all nodes: node 0 repeated at the end; in 3D the section through
// the axis in the plane y = 0 of space.
void interface_grid(std::ostream& out, const internal::ResultsFile& f, const std::string& file,
                    const FrameInfo& fr) {
  grid_head(out, fr);
  out << "        <Topology TopologyType=\"Polyline\" NumberOfElements=\"1\" "
      << "NodesPerElement=\"" << fr.m + 1 << "\">\n"
      << "          <DataItem Dimensions=\"1 " << fr.m + 1
      << "\" NumberType=\"Int\" Format=\"XML\">";
  for (hsize_t i = 0; i < fr.m; ++i) out << i << ' ';
  out << "0</DataItem>\n"
      << "        </Topology>\n"
      << "        <Geometry GeometryType=\"" << (fr.three_d ? "XYZ" : "XY") << "\">\n";
  const std::string path = fr.base + (fr.three_d ? "/interface_xyz" : "/interface");
  hdf_item(out, "          ", file, path, internal::dataset_dims(f.id(), path));
  out << "        </Geometry>\n"
      << "      </Grid>\n";
}

// The temporal collection of one part; empty text when no frame (mesh) has it.
std::string collection(const internal::ResultsFile& f, const std::string& file,
                       const std::string& part) {
  std::ostringstream body;
  body.precision(12);
  if (part == "fem") {
    for (const auto& name : f.mesh_names()) fem_grid(body, f, file, name);
  } else {
    for (const auto& name : f.frame_names()) {
      const FrameInfo fr = frame_info(f, name);
      if (part == "grains" && fr.n > 0) grains_grid(body, f, file, fr);
      if (part == "liquid" && fr.n > 0 && internal::exists(f.id(), fr.base + "/liquid/cells"))
        liquid_grid(body, f, file, fr);
      if (part == "interface" && fr.m > 1) interface_grid(body, f, file, fr);
    }
  }
  if (body.str().empty()) return "";
  return "    <Grid Name=\"" + part + "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n" +
         body.str() + "    </Grid>\n";
}

void write_text(const std::filesystem::path& path, const std::string& domain) {
  std::ofstream os(path);
  os << "<?xml version=\"1.0\" ?>\n"
     << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
     << "<Xdmf Version=\"3.0\">\n"
     << "  <Domain>\n"
     << domain << "  </Domain>\n"
     << "</Xdmf>\n";
  if (!os) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

const std::vector<std::string>& xdmf_parts() {
  static const std::vector<std::string> parts{"grains", "interface", "liquid", "fem"};
  return parts;
}

std::filesystem::path xdmf_part_path(const std::filesystem::path& xdmf, const std::string& part) {
  return xdmf.parent_path() / (xdmf.stem().string() + "_" + part + ".xdmf");
}

std::vector<std::filesystem::path> write_xdmf(const std::filesystem::path& h5,
                                              const std::filesystem::path& xdmf) {
  const internal::ResultsFile f(h5);
  const std::string file = h5.filename().string();
  std::string all;
  std::vector<std::filesystem::path> written{xdmf};
  for (const auto& part : xdmf_parts()) {
    const std::string c = collection(f, file, part);
    const auto path = xdmf_part_path(xdmf, part);
    std::filesystem::remove(path);  // a part the file no longer has (plot rerun on a cut file)
    if (c.empty()) continue;
    all += c;
    write_text(path, c);
    written.push_back(path);
  }
  write_text(xdmf, all);
  return written;
}

}  // namespace mushy::results
