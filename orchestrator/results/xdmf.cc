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

// The FEM meshes as a second temporal collection (time = reduction, as for the frames): the
// modelled half as stored, quadrilaterals with the cell fields. Mirroring is left to ParaView
// (Reflect): an XDMF function over hyperslabs is not read reliably by its readers.
void fem_collection(std::ostream& out, const internal::ResultsFile& f, const std::string& file) {
  const auto names = f.mesh_names();
  if (names.empty()) return;
  out << "    <Grid Name=\"fem\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& name : names) {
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
  out << "    </Grid>\n";
}

}  // namespace

void write_xdmf(const std::filesystem::path& h5, const std::filesystem::path& xdmf) {
  const internal::ResultsFile f(h5);
  const std::string file = h5.filename().string();
  std::ostringstream out;
  out.precision(12);
  out << "<?xml version=\"1.0\" ?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"frames\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& name : f.frame_names()) {
    const std::string base = "/frames/" + name;
    const double reduction = f.number_attribute(base, "reduction");
    const auto pos = internal::dataset_dims(f.id(), base + "/position");
    const auto iface = internal::dataset_dims(f.id(), base + "/interface");
    const hsize_t n = pos.at(0), m = iface.at(0);
    // Axisymmetric frames (attribute dimension 3): x, y, z grain centres, tetrahedra.
    const bool three_d = f.number_attribute(base, "dimension") == 3;
    out << "      <Grid Name=\"" << name << "\" GridType=\"Collection\" "
        << "CollectionType=\"Spatial\">\n"
        << "        <Time Value=\"" << reduction << "\"/>\n";
    if (n > 0) {
      out << "        <Grid Name=\"grains\" GridType=\"Uniform\">\n"
          << "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
          << "\" NodesPerElement=\"1\"/>\n"
          << "          <Geometry GeometryType=\"" << (three_d ? "XYZ" : "XY") << "\">\n";
      hdf_item(out, "            ", file, base + "/position", pos);
      out << "          </Geometry>\n";
      struct GrainAttribute {
        const char* name;
        const char* type;
      };
      static constexpr GrainAttribute attributes_2d[] = {
          {"sin_phi", "Scalar"},   {"angle", "Scalar"}, {"omega", "Scalar"},
          {"velocity", "Vector"},  {"force", "Vector"}, {"semi_axes", "Vector"},
          {"major_axis", "Vector"}};
      // 3D: oriented glyphs from axis (the glyph's x turned onto it) and glyph_scale (2a, 2b, 2b,
      // scaled by components); the quaternion as a 4-component "Matrix" attribute.
      static constexpr GrainAttribute attributes_3d[] = {
          {"sin_phi", "Scalar"},   {"axis", "Vector"},        {"quaternion", "Matrix"},
          {"semi_axes", "Vector"}, {"glyph_scale", "Vector"}, {"velocity", "Vector"},
          {"omega", "Vector"},     {"force", "Vector"}};
      const auto attributes = three_d ? std::span<const GrainAttribute>(attributes_3d)
                                      : std::span<const GrainAttribute>(attributes_2d);
      for (const auto& a : attributes) {
        const std::string path = base + "/" + a.name;
        out << "          <Attribute Name=\"" << a.name << "\" AttributeType=\"" << a.type
            << "\" Center=\"Node\">\n";
        hdf_item(out, "            ", file, path, internal::dataset_dims(f.id(), path));
        out << "          </Attribute>\n";
      }
      out << "        </Grid>\n";
    }
    const std::string cells = base + "/liquid/cells";
    if (n > 0 && internal::exists(f.id(), cells)) {
      // Every liquid cell, exterior and holes included: status tells them apart (threshold
      // status 0..1 for the liquid itself).
      const auto dims = internal::dataset_dims(f.id(), cells);
      out << "        <Grid Name=\"liquid\" GridType=\"Uniform\">\n"
          << "          <Topology TopologyType=\"" << (three_d ? "Tetrahedron" : "Triangle")
          << "\" NumberOfElements=\"" << dims.at(0) << "\" NodesPerElement=\"" << (three_d ? 4 : 3)
          << "\">\n";
      hdf_item(out, "            ", file, cells, dims, "UInt", 4);
      out << "          </Topology>\n"
          << "          <Geometry GeometryType=\"" << (three_d ? "XYZ" : "XY") << "\">\n";
      hdf_item(out, "            ", file, base + "/position", pos);
      out << "          </Geometry>\n";
      const struct {
        const char* name;
        const char* number_type;
        int precision;
      } cell_attributes[] = {
          {"pressure", "Float", 8}, {"solid_fraction", "Float", 8}, {"status", "UChar", 1}};
      for (const auto& a : cell_attributes) {
        const std::string path = base + "/liquid/" + a.name;
        out << "          <Attribute Name=\"" << a.name
            << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
        hdf_item(out, "            ", file, path, internal::dataset_dims(f.id(), path),
                 a.number_type, a.precision);
        out << "          </Attribute>\n";
      }
      out << "        </Grid>\n";
    }
    if (m > 1) {
      // One closed polyline through all nodes: node 0 repeated at the end.
      out << "        <Grid Name=\"interface\" GridType=\"Uniform\">\n"
          << "          <Topology TopologyType=\"Polyline\" NumberOfElements=\"1\" "
          << "NodesPerElement=\"" << m + 1 << "\">\n"
          << "            <DataItem Dimensions=\"1 " << m + 1
          << "\" NumberType=\"Int\" Format=\"XML\">";
      for (hsize_t i = 0; i < m; ++i) out << i << ' ';
      out << "0</DataItem>\n"
          << "          </Topology>\n"
          << "          <Geometry GeometryType=\"" << (three_d ? "XYZ" : "XY") << "\">\n";
      // 3D: the section through the axis in the plane y = 0 of space.
      const std::string path = base + (three_d ? "/interface_xyz" : "/interface");
      hdf_item(out, "            ", file, path, internal::dataset_dims(f.id(), path));
      out << "          </Geometry>\n"
          << "        </Grid>\n";
    }
    out << "      </Grid>\n";
  }
  out << "    </Grid>\n";
  fem_collection(out, f, file);
  out << "  </Domain>\n"
      << "</Xdmf>\n";

  std::ofstream os(xdmf);
  os << out.str();
  if (!os) throw std::runtime_error("cannot write " + xdmf.string());
}

}  // namespace mushy::results
