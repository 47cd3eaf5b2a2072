#include "xdmf.hpp"

#include <algorithm>
#include <charconv>
#include <sstream>

namespace granflow::hdf5_output {

namespace {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}
// Shortest text that reads back as the same double.
std::string num(double v) {
  char b[40];
  auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

std::string data_item(const std::string& file, const std::string& dims, const char* type, int precision,
                      const std::string& path) {
  return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"" + std::to_string(precision) +
         "\" Format=\"HDF\">" + xml_escape(file + ":" + path) + "</DataItem>";
}

}  // namespace

// HDF5 link names may not hold '/' (a path separator) nor be "."; instance names are free text.
std::string link_name(std::string s) {
  std::replace(s.begin(), s.end(), '/', '_');
  return s == "." || s.empty() ? "_" : s;
}

std::string xdmf_text(const std::string& file, const std::vector<SnapshotRecord>& snapshots,
                      const std::vector<std::string>& fields, const GridFields* grid) {
  auto want = [&](const char* f) { return std::find(fields.begin(), fields.end(), f) != fields.end(); };
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n";
  x << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& s : snapshots) {
    const std::string base = "/snapshots/" + s.name + "/", n = std::to_string(s.n);
    x << "   <Grid Name=\"particles_" << s.name << "\" GridType=\"Uniform\">\n";
    x << "    <Time Value=\"" << num(s.time) << "\"/>\n";
    x << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n";
    x << "    <Geometry GeometryType=\"XYZ\">" << data_item(file, n + " 3", "Float", 8, base + "position")
      << "</Geometry>\n";
    for (const char* f : {"velocity", "angular_velocity"})
      if (want(f))
        x << "    <Attribute Name=\"" << f << "\" AttributeType=\"Vector\" Center=\"Node\">"
          << data_item(file, n + " 3", "Float", 8, base + f) << "</Attribute>\n";
    if (want("radius"))
      x << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">"
        << data_item(file, n, "Float", 8, base + "radius") << "</Attribute>\n";
    if (want("species"))
      x << "    <Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\">"
        << data_item(file, n, "Int", 4, base + "species") << "</Attribute>\n";
    if (want("id"))
      x << "    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">"
        << data_item(file, n, "Int", 8, base + "id") << "</Attribute>\n";
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n";
  if (grid) {
    const GridFields& gf = *grid;
    const GridSpec& g = gf.spec();
    const std::string cells =
        std::to_string(g.cells[2]) + " " + std::to_string(g.cells[1]) + " " + std::to_string(g.cells[0]);
    const std::string nodes =
        std::to_string(g.cells[2] + 1) + " " + std::to_string(g.cells[1] + 1) + " " + std::to_string(g.cells[0] + 1);
    // XDMF lists CoRectMesh origin and spacing slowest axis first: z, y, x.
    const std::string origin = num(g.origin.z()) + " " + num(g.origin.y()) + " " + num(g.origin.x());
    const std::string spacing = num(g.spacing.z()) + " " + num(g.spacing.y()) + " " + num(g.spacing.x());
    x << "  <Grid Name=\"gas\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& s : snapshots) {
      if (!s.grid) continue;
      x << "   <Grid Name=\"gas_" << s.name << "\" GridType=\"Uniform\">\n";
      x << "    <Time Value=\"" << num(s.time) << "\"/>\n";
      x << "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << nodes << "\"/>\n";
      x << "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
        << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" << origin
        << "</DataItem>\n"
        << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" << spacing
        << "</DataItem>\n    </Geometry>\n";
      const auto names = gf.names();
      for (std::size_t f = 0; f < names.size(); ++f) {
        const int c = gf.components(static_cast<int>(f));
        if (c != 1 && c != 3) continue;  // XDMF has scalars and 3-vectors; the .h5 has every field
        const std::string path = "/grid/" + s.name + "/" + link_name(names[f]);
        x << "    <Attribute Name=\"" << xml_escape(names[f]) << "\" AttributeType=\"" << (c == 1 ? "Scalar" : "Vector")
          << "\" Center=\"Cell\">" << data_item(file, c == 1 ? cells : cells + " 3", "Float", 8, path)
          << "</Attribute>\n";
      }
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n";
  }
  x << " </Domain>\n</Xdmf>\n";
  return x.str();
}

}  // namespace granflow::hdf5_output
