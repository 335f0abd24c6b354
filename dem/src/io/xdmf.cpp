#include "io/xdmf.hpp"
#include "fibredem/io/output_layout.hpp"
#include "fibredem/types.hpp"
#include <cstdio>
#include <fmt/format.h>
#include <fstream>

namespace fibredem::xdmf {

namespace {

std::string data_item(const std::string& h5, const std::string& path, size_t rows, int cols,
                      bool integer) {
  if (!layout::declared(layout::File::Snapshot, path))
    throw Error(fmt::format("XDMF: '{}' is not a dataset of the snapshot layout", path));
  const std::string dims = cols == 1 ? fmt::format("{}", rows) : fmt::format("{} {}", rows, cols);
  return fmt::format(
      R"(<DataItem Dimensions="{}" NumberType="{}" Precision="{}" Format="HDF">{}:{}</DataItem>)",
      dims, integer ? "Int" : "Float", integer ? 4 : 8, h5, path);
}

}  // namespace

void write(const std::string& xdmf_path, const std::vector<Snapshot>& snapshots) {
  std::string xml =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"fibres\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Snapshot& s : snapshots) {
    const std::string topology =
        s.bonds > 0 ? fmt::format(
                          "<Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" "
                          "NumberOfElements=\"{}\">\n     {}\n    </Topology>",
                          s.bonds, data_item(s.file, "/bonds/pairs", s.bonds, 2, true))
                    : fmt::format(
                          "<Topology TopologyType=\"Polyvertex\" NodesPerElement=\"1\" "
                          "NumberOfElements=\"{}\">\n     {}\n    </Topology>",
                          s.beads, data_item(s.file, "/vertices", s.beads, 1, true));
    xml += fmt::format(
        "   <Grid Name=\"{}\" GridType=\"Uniform\">\n    <Time Value=\"{:.17g}\"/>\n    {}\n"
        "    <Geometry GeometryType=\"XYZ\">\n     {}\n    </Geometry>\n",
        s.name, s.time, topology, data_item(s.file, "/position", s.beads, 3, false));
    const struct {
      const char* name;
      const char* type;
      int cols;
      bool integer;
    } attributes[] = {{"radius", "Scalar", 1, false},
                      {"fibre", "Scalar", 1, true},
                      {"velocity", "Vector", 3, false}};
    for (const auto& a : attributes)
      xml += fmt::format(
          "    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n     {}\n"
          "    </Attribute>\n",
          a.name, a.type, data_item(s.file, std::string("/") + a.name, s.beads, a.cols, a.integer));
    xml += "   </Grid>\n";
  }
  xml += "  </Grid>\n </Domain>\n</Xdmf>\n";

  // Write beside and rename, so a reader never sees half a file.
  const std::string part = xdmf_path + ".part";
  std::ofstream out(part, std::ios::trunc);
  out << xml;
  out.close();
  if (!out || std::rename(part.c_str(), xdmf_path.c_str()) != 0)
    throw Error(fmt::format("XDMF file '{}': cannot be written", xdmf_path));
}

}  // namespace fibredem::xdmf
