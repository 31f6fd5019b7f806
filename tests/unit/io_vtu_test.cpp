/// The .vtu reader's refusals for binary and appended data and for XML errors: each names the file,
/// the line and what the file has against what is supported. (ASCII refusals: io_test.cpp.)
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "molar/io/io.hpp"

namespace io = molar::io;

namespace {

/// RFC 4648 base64, written here so that the test does not trust the reader's decoder.
std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t(std::uint8_t(bytes[i])) << 16) |
                            (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8) | std::uint8_t(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out += digits[(v >> (6 * k)) & 63];
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v =
        (std::uint32_t(std::uint8_t(bytes[i])) << 16) | (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += digits[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

template <class T>
std::string raw(const std::vector<T>& values) {
  std::string s(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(s.data(), values.data(), s.size());
  return s;
}

/// A binary block as VTK writes it: a UInt32 byte count, then the data, each base64 on its own.
template <class T>
std::string block(const std::vector<T>& values, std::uint32_t declared_bytes) {
  return base64(raw(std::vector<std::uint32_t>{declared_bytes})) + base64(raw(values));
}

/// One tetrahedron, with the given Points and connectivity DataArray elements.
std::string vtu(const std::string& points_array, const std::string& connectivity_array,
                const std::string& vtk_attributes = "byte_order=\"LittleEndian\"",
                const std::string& tail = "") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" " + vtk_attributes +
         ">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n<Points>\n" +
         points_array + "\n</Points>\n<Cells>\n" + connectivity_array +
         "\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">4</DataArray>\n"
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10</DataArray>\n</Cells>\n</Piece>\n"
         "</UnstructuredGrid>\n" +
         tail + "</VTKFile>\n";
}

const std::vector<double> tet_xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
const std::string ascii_points =
    "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0 0 0 "
    "1</DataArray>";
const std::string ascii_conn =
    "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>";

std::string binary_points(std::uint32_t declared = 96, const std::string& type = "Float64") {
  return "<DataArray type=\"" + type + "\" NumberOfComponents=\"3\" format=\"binary\">\n" +
         block(tet_xyz, declared) + "\n</DataArray>";
}

/// "LINE: message" of the InputError, or "" when none is thrown.
std::string error_of(const std::string& text) {
  try {
    io::read_mesh_from_buffer("t.vtu", text, "vtu");
  } catch (const io::InputError& e) {
    return std::to_string(e.line()) + ": " + e.what();
  }
  return "";
}

TEST(VtuBinary, OurEncoderIsReadBack) {
  // The fixtures below are refused for what they break, not for how the blocks are encoded.
  io::MeshData m = io::read_mesh_from_buffer("t.vtu", vtu(binary_points(), ascii_conn), "vtu");
  EXPECT_EQ(m.points.xyz, tet_xyz);
  EXPECT_EQ(m.tets, (std::vector<io::Tet>{{0, 1, 2, 3}}));
  // A UTF-8 byte order mark before the XML declaration.
  EXPECT_EQ(
      io::read_mesh_from_buffer("t.vtu", "\xEF\xBB\xBF" + vtu(ascii_points, ascii_conn), "vtu").points.size(),
      4u);
}

TEST(VtuBinary, SizesAndTypes) {
  // A header that declares fewer bytes than the array needs.
  EXPECT_EQ(error_of(vtu(binary_points(88), ascii_conn)),
            "6: t.vtu:6: DataArray 'Points' holds 88 bytes, expected 96 (12 values of Float64)");
  // A header that declares more bytes than follow.
  EXPECT_NE(error_of(vtu(binary_points(200), ascii_conn))
                .find("6: t.vtu:6: DataArray 'Points': header declares 200 bytes, only 96 follow"),
            std::string::npos);
  EXPECT_NE(error_of(vtu(binary_points(96, "Float16"), ascii_conn))
                .find("6: t.vtu:6: DataArray 'Points' has type 'Float16': supported are Int8, UInt8"),
            std::string::npos);
  const std::string real_conn =
      "<DataArray type=\"Float64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>";
  EXPECT_NE(error_of(vtu(ascii_points, real_conn))
                .find("9: t.vtu:9: DataArray 'connectivity' has type Float64: an integer type is needed"),
            std::string::npos);
  EXPECT_NE(error_of(vtu(ascii_points, ascii_conn, "byte_order=\"MiddleEndian\""))
                .find("2: t.vtu:2: byte_order 'MiddleEndian'"),
            std::string::npos);
  EXPECT_NE(error_of(vtu(ascii_points, ascii_conn, "header_type=\"UInt16\"")).find("(UInt32 or UInt64)"),
            std::string::npos);
  EXPECT_NE(
      error_of(vtu(ascii_points, ascii_conn, "compressor=\"vtkLZMADataCompressor\""))
          .find("compressor 'vtkLZMADataCompressor' is not supported (only vtkZLibDataCompressor, or none)"),
      std::string::npos);
  const std::string raw_format =
      "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"hex\">00</DataArray>";
  EXPECT_NE(error_of(vtu(raw_format, ascii_conn))
                .find("format 'hex': supported are \"ascii\", \"binary\" and \"appended\""),
            std::string::npos);
}

TEST(VtuAppended, OffsetsAndSections) {
  const std::string appended_points =
      "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\"/>";
  const std::string data = raw(std::vector<std::uint32_t>{96}) + raw(tet_xyz);
  // Raw appended bytes, which are not XML (here they hold '<' and NUL bytes), are read by offset.
  std::string ok = vtu(appended_points, ascii_conn, "byte_order=\"LittleEndian\"",
                       "<AppendedData encoding=\"raw\">\n_" + data + "\n</AppendedData>\n");
  ASSERT_NE(ok.find('\0'), std::string::npos);
  EXPECT_EQ(io::read_mesh_from_buffer("t.vtu", ok, "vtu").points.xyz, tet_xyz);
  // No <AppendedData> at all.
  EXPECT_NE(
      error_of(vtu(appended_points, ascii_conn))
          .find("6: t.vtu:6: DataArray 'Points' has format=\"appended\" but the file has no <AppendedData>"),
      std::string::npos);
  // An offset past the end of the appended data.
  std::string far = ok;
  far.replace(far.find("offset=\"0\""), 10, "offset=\"999\"");
  EXPECT_NE(error_of(far).find("offset '999' is not within the appended data (101 bytes)"),
            std::string::npos);
  // The data ends before the array does.
  std::string cut = vtu(appended_points, ascii_conn, "byte_order=\"LittleEndian\"",
                        "<AppendedData encoding=\"raw\">\n_" + data.substr(0, 40) + "\n</AppendedData>\n");
  EXPECT_NE(error_of(cut).find("header declares 96 bytes, only 37 follow"), std::string::npos);
  // No closing tag.
  std::string open = vtu(appended_points, ascii_conn, "byte_order=\"LittleEndian\"",
                         "<AppendedData encoding=\"raw\">\n_" + data);
  EXPECT_NE(error_of(open).find("<AppendedData> without its '_' marker and </AppendedData>"),
            std::string::npos);
  std::string hex = ok;
  hex.replace(hex.find("encoding=\"raw\""), 14, "encoding=\"hex\"");
  EXPECT_NE(error_of(hex).find("AppendedData encoding 'hex' is not supported (raw or base64)"),
            std::string::npos);
}

TEST(VtuXml, ErrorsHaveTheirLine) {
  // pugixml reports byte offsets; the reader turns them into lines.
  std::string mismatch = vtu(ascii_points, ascii_conn);
  mismatch.replace(mismatch.find("</Cells>"), 8, "</Cellz>");
  EXPECT_NE(error_of(mismatch).find("12: t.vtu:12: malformed XML: Start-end tags mismatch"),
            std::string::npos);
  std::string unclosed = vtu(ascii_points, ascii_conn);
  unclosed = unclosed.substr(0, unclosed.find("</Points>"));
  EXPECT_EQ(error_of(unclosed), "5: t.vtu:5: <Points> without </Points> (the file ends first)");
  EXPECT_NE(
      error_of("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">\n<Oops attr=>\n</VTKFile>\n")
          .find("3: t.vtu:3: malformed XML"),
      std::string::npos);
}

TEST(VtuAscii, UnderflowIsCounted) {
  io::ReadReport report;
  const std::string tiny =
      "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n0 0 0\n1e-330 0 0\n0 1 0 0 0 "
      "1\n</DataArray>";
  io::MeshData m = io::read_mesh_from_buffer("t.vtu", vtu(tiny, ascii_conn), "vtu", &report);
  EXPECT_EQ(m.points.xyz[3], 0.0);
  EXPECT_EQ(report.underflows, 1u);
  EXPECT_EQ(report.first_underflow, "t.vtu:8: '1e-330'");
}

}  // namespace
