/// \file read_vtu.cpp
/// The `.vtu` reader (VTK XML UnstructuredGrid; "VTK File Formats", VTK User's Guide, 11th ed.,
/// and the VTK wiki's description of the binary and appended encodings). pugixml parses the XML;
/// this file decodes the DataArrays: ASCII, inline binary (base64), appended data (raw or base64),
/// each optionally compressed with vtkZLibDataCompressor; any integer or Float32/Float64 type.
/// Only tetrahedral cells (VTK_TETRA) are supported. Errors name the file and the line, which is
/// computed from pugixml's byte offsets.
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <optional>
#include <pugixml.hpp>
#include <string>
#include <vector>

#include "molar/io/mesh.hpp"
#include "scan.hpp"
#include "vtk_binary.hpp"

namespace molar::io::detail {
namespace {

/// Line numbers for byte offsets, counted incrementally as the offsets move forward.
class LineCounter {
 public:
  explicit LineCounter(std::string_view text) : text_(text) {}
  std::size_t line_at(std::size_t pos) {
    pos = std::min(pos, text_.size());
    if (pos < pos_) {
      pos_ = 0;
      line_ = 1;
    }
    line_ += static_cast<std::size_t>(std::count(text_.begin() + static_cast<std::ptrdiff_t>(pos_),
                                                 text_.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
    pos_ = pos;
    return line_;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

/// Everything the DataArrays of one file share: the file's encoding attributes and its appended
/// data section.
struct Encoding {
  bool big_endian = false;
  std::size_t header_bytes = 4;  ///< header_type UInt32 (VTK's default) or UInt64
  bool zlib = false;             ///< compressor="vtkZLibDataCompressor"
  std::string_view appended;     ///< the bytes after the '_' of <AppendedData>
  bool appended_base64 = false;
  bool have_appended = false;
};

/// A reader of one file; every failure names the file and a line.
class VtuReader {
 public:
  VtuReader(std::string_view name, std::string_view bytes, ReadReport* report)
      : name_(name), bytes_(bytes), lines_(bytes), report_(report) {}

  MeshData read();

 private:
  [[noreturn]] void fail_at(std::size_t offset, const std::string& reason) {
    throw InputError(std::string(name_), lines_.line_at(offset), reason);
  }
  std::size_t offset_of(const pugi::xml_node& n) const {
    std::ptrdiff_t o = n.offset_debug();
    // offset_debug points at the name; the tag's '<' is one before it.
    return o <= 0 ? 0 : static_cast<std::size_t>(o - (n.type() == pugi::node_element ? 1 : 0));
  }
  [[noreturn]] void fail_xml(const pugi::xml_parse_result& result, std::string_view xml_text);

  /// The payload bytes of a binary DataArray (header removed, inflated), checked to hold exactly
  /// `expected` values of `type`.
  std::string binary_payload(const pugi::xml_node& array, const std::string& array_name,
                             std::string_view format, std::uint64_t expected, const VtkType& type);
  std::string unpack(std::string_view raw, std::size_t tag_offset, const std::string& array_name,
                     std::uint64_t max_bytes);

  enum class Want { coordinate, integer };
  /// Decodes `expected` values of a DataArray and calls `sink(i, value)` for each.
  template <class Sink>
  void values(const pugi::xml_node& array, std::uint64_t expected, Want want, Sink&& sink);

  std::string_view name_;
  std::string_view bytes_;
  LineCounter lines_;
  ReadReport* report_;
  Encoding enc_;
};

void VtuReader::fail_xml(const pugi::xml_parse_result& result, std::string_view xml_text) {
  const std::size_t at = static_cast<std::size_t>(std::max<std::ptrdiff_t>(result.offset, 0));
  if (result.status == pugi::status_end_element_mismatch && at + 1 >= xml_text.size()) {
    // Name the innermost element left open before the error: scan the tags up to it.
    std::vector<std::pair<std::string_view, std::size_t>> open;
    std::size_t pos = 0;
    const std::size_t stop = xml_text.size();
    while (pos < stop) {
      std::size_t lt = xml_text.find('<', pos);
      if (lt == std::string_view::npos || lt >= stop) break;
      if (xml_text.substr(lt, 4) == "<!--") {
        std::size_t end = xml_text.find("-->", lt);
        pos = end == std::string_view::npos ? stop : end + 3;
        continue;
      }
      std::size_t gt = xml_text.find('>', lt);
      if (gt == std::string_view::npos || gt >= stop) break;
      std::string_view tag = xml_text.substr(lt + 1, gt - lt - 1);
      pos = gt + 1;
      if (tag.empty() || tag.front() == '?' || tag.front() == '!' || tag.back() == '/') continue;
      std::size_t end = 0;
      while (end < tag.size() && !is_blank(tag[end]) && tag[end] != '\n') ++end;
      std::string_view tag_name = tag.substr(0, end);
      if (tag_name.front() == '/') {
        if (!open.empty() && open.back().first == tag_name.substr(1)) open.pop_back();
      } else {
        open.emplace_back(tag_name, lt);
      }
    }
    if (!open.empty())
      fail_at(open.back().second, "<" + std::string(open.back().first) + "> without </" +
                                      std::string(open.back().first) + "> (the file ends first)");
  }
  fail_at(at, std::string("malformed XML: ") + result.description());
}

std::string VtuReader::unpack(std::string_view raw, std::size_t tag_offset, const std::string& array_name,
                              std::uint64_t max_bytes) {
  const std::size_t hb = enc_.header_bytes;
  const auto* p = reinterpret_cast<const unsigned char*>(raw.data());
  auto short_data = [&](const std::string& what) {
    fail_at(tag_offset, "DataArray '" + array_name + "': binary data ends inside its " + what + " (" +
                            std::to_string(raw.size()) + " bytes)");
  };
  if (!enc_.zlib) {
    if (raw.size() < hb) short_data("header");
    std::uint64_t n = unsigned_word(p, hb, enc_.big_endian);
    if (n > raw.size() - hb)
      fail_at(tag_offset, "DataArray '" + array_name + "': header declares " + std::to_string(n) +
                              " bytes, only " + std::to_string(raw.size() - hb) + " follow");
    return std::string(raw.substr(hb, static_cast<std::size_t>(n)));
  }
  // vtkZLibDataCompressor: [blocks, block size, last block size, compressed size of each block],
  // then the zlib streams one after the other.
  if (raw.size() < 3 * hb) short_data("compression header");
  const std::uint64_t blocks = unsigned_word(p, hb, enc_.big_endian);
  const std::uint64_t block_size = unsigned_word(p + hb, hb, enc_.big_endian);
  const std::uint64_t last_size = unsigned_word(p + 2 * hb, hb, enc_.big_endian);
  if (blocks > (raw.size() - 3 * hb) / hb) short_data("compression header");
  std::uint64_t total = blocks == 0 ? 0 : (blocks - 1) * block_size + (last_size ? last_size : block_size);
  if ((blocks > 1 && block_size > max_bytes) || total > max_bytes || last_size > block_size)
    fail_at(tag_offset, "DataArray '" + array_name + "': compression header declares " +
                            std::to_string(total) + " bytes, the array holds " + std::to_string(max_bytes));
  std::size_t pos = static_cast<std::size_t>((3 + blocks) * hb);
  std::string out;
  out.resize(static_cast<std::size_t>(total));
  std::size_t written = 0;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t csize = unsigned_word(p + (3 + b) * hb, hb, enc_.big_endian);
    if (csize > raw.size() - pos) short_data("compressed block " + std::to_string(b));
    const std::uint64_t want = (b + 1 == blocks && last_size) ? last_size : block_size;
    uLongf got = static_cast<uLongf>(want);
    int rc = uncompress(reinterpret_cast<Bytef*>(out.data() + written), &got,
                        reinterpret_cast<const Bytef*>(raw.data() + pos), static_cast<uLong>(csize));
    if (rc != Z_OK || got != want)
      fail_at(tag_offset, "DataArray '" + array_name + "': compressed block " + std::to_string(b) +
                              " does not inflate to its " + std::to_string(want) + " bytes (zlib: " +
                              (rc == Z_OK ? std::string("size mismatch") : std::string(zError(rc))) + ")");
    written += static_cast<std::size_t>(want);
    pos += static_cast<std::size_t>(csize);
  }
  return out;
}

std::string VtuReader::binary_payload(const pugi::xml_node& array, const std::string& array_name,
                                      std::string_view format, std::uint64_t expected, const VtkType& type) {
  const std::size_t tag = offset_of(array);
  const std::uint64_t want = expected * type.size;
  std::string raw;
  std::string_view raw_view;
  if (format == "binary") {
    const pugi::xml_node text = array.first_child();
    std::string_view content = text ? std::string_view(text.value()) : std::string_view();
    Base64Result r = base64_decode(content, raw);
    if (r.bad_at)
      fail_at(text ? offset_of(text) + *r.bad_at : tag,
              "DataArray '" + array_name + "' (format=\"binary\"): " + quoted(content.substr(*r.bad_at, 1)) +
                  " is not a base64 character");
    raw_view = raw;
  } else {  // appended
    if (!enc_.have_appended)
      fail_at(tag,
              "DataArray '" + array_name + "' has format=\"appended\" but the file has no <AppendedData>");
    std::int64_t offset = 0;
    if (!parse_int(array.attribute("offset").value(), offset) || offset < 0 ||
        static_cast<std::uint64_t>(offset) > enc_.appended.size())
      fail_at(tag, "DataArray '" + array_name + "': offset " + quoted(array.attribute("offset").value()) +
                       " is not within the appended data (" + std::to_string(enc_.appended.size()) +
                       " bytes)");
    std::string_view from = enc_.appended.substr(static_cast<std::size_t>(offset));
    if (!enc_.appended_base64) {
      raw_view = from;
    } else {
      // Header and data are separately padded base64 blocks (VTK's writer): decode the header
      // first to learn how many bytes follow.
      const std::size_t hb = enc_.header_bytes;
      auto bad = [&](const Base64Result& r) {
        if (r.bad_at)
          fail_at(tag, "DataArray '" + array_name + "': appended base64 data has the non-base64 character " +
                           quoted(from.substr(*r.bad_at, 1)));
      };
      auto word = [&](std::size_t k) {
        return unsigned_word(reinterpret_cast<const unsigned char*>(raw.data()) + k * hb, hb,
                             enc_.big_endian);
      };
      std::size_t header = enc_.zlib ? 3 * hb : hb;
      Base64Result r = base64_decode(from, raw, header);
      bad(r);
      if (raw.size() < header)
        fail_at(tag, "DataArray '" + array_name + "': appended data ends in its header");
      std::uint64_t body = 0;
      if (enc_.zlib) {
        const std::uint64_t blocks = word(0);
        if (blocks > from.size() / hb) fail_at(tag, "DataArray '" + array_name + "': bad compression header");
        header = static_cast<std::size_t>((3 + blocks) * hb);
        raw.clear();
        r = base64_decode(from, raw, header);
        bad(r);
        if (raw.size() < header)
          fail_at(tag, "DataArray '" + array_name + "': appended data ends in its header");
        for (std::uint64_t b = 0; b < blocks; ++b) body += word(static_cast<std::size_t>(3 + b));
      } else {
        body = word(0);
      }
      if (body > from.size())
        fail_at(tag, "DataArray '" + array_name + "': header declares " + std::to_string(body) +
                         " bytes, more than the appended data holds");
      bad(base64_decode(from.substr(r.consumed), raw, static_cast<std::size_t>(body)));
      raw_view = raw;
    }
  }
  std::string payload = unpack(raw_view, tag, array_name, want);
  if (payload.size() != want)
    fail_at(tag, "DataArray '" + array_name + "' holds " + std::to_string(payload.size()) +
                     " bytes, expected " + std::to_string(want) + " (" + std::to_string(expected) +
                     " values of " + array.attribute("type").value() + ")");
  return payload;
}

template <class Sink>
void VtuReader::values(const pugi::xml_node& array, std::uint64_t expected, Want want, Sink&& sink) {
  // Points' array often has no Name: call it by its section in messages.
  const std::string array_name =
      array.attribute("Name") ? array.attribute("Name").value() : array.parent().name();
  const std::size_t tag = offset_of(array);
  const std::string_view type_name = array.attribute("type").value();
  const std::optional<VtkType> type = vtk_type(type_name);
  if (!type)
    fail_at(tag, "DataArray '" + array_name + "' has type " + quoted(type_name) +
                     ": supported are Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, "
                     "Float64");
  if (want == Want::integer && type->kind == VtkType::real)
    fail_at(tag, "DataArray '" + array_name + "' has type " + std::string(type_name) +
                     ": an integer type is needed");
  const std::string_view format = array.attribute("format").value();
  auto what = [&](std::uint64_t i) {
    return [&array_name, i, expected] {
      return "value " + std::to_string(i) + " of " + std::to_string(expected) + " in DataArray '" +
             array_name + "'";
    };
  };
  if (format == "ascii") {
    const pugi::xml_node text = array.first_child();
    std::string_view content = text.type() == pugi::node_pcdata ? std::string_view(text.value()) : "";
    const std::size_t start = text.type() == pugi::node_pcdata ? offset_of(text) : tag;
    const std::size_t first_line = lines_.line_at(start);
    Scanner s(name_, content, false, first_line, report_);
    const std::size_t end_line =
        first_line + static_cast<std::size_t>(std::count(content.begin(), content.end(), '\n'));
    for (std::uint64_t i = 0; i < expected; ++i) {
      if (s.at_end())
        throw InputError(std::string(name_), end_line,
                         "DataArray '" + array_name + "' ends after " + std::to_string(i) +
                             " values, expected " + std::to_string(expected));
      std::string error = want == Want::coordinate ? sink(i, s.coordinate(false, what(i)), std::int64_t{0})
                                                   : sink(i, 0.0, s.integer(false, what(i)));
      if (!error.empty()) s.fail(error);
    }
    if (!s.at_end()) {
      s.token();
      s.fail("DataArray '" + array_name + "' has more than the " + std::to_string(expected) +
             " values declared");
    }
    return;
  }
  if (format != "binary" && format != "appended")
    fail_at(tag, "DataArray '" + array_name + "' has format " + quoted(format) +
                     ": supported are \"ascii\", \"binary\" and \"appended\"");
  const std::string payload = binary_payload(array, array_name, format, expected, *type);
  const auto* p = reinterpret_cast<const unsigned char*>(payload.data());
  for (std::uint64_t i = 0; i < expected; ++i) {
    Value v = binary_value(p + i * type->size, *type, enc_.big_endian);
    if (!v.fits)
      fail_at(tag, "value " + std::to_string(i) + " of DataArray '" + array_name + "' is too large");
    if (want == Want::coordinate && !std::isfinite(v.real))
      fail_at(tag, "non-finite coordinate (" + what(i)() + ")");
    if (!v.is_integer && want == Want::integer) fail_at(tag, "not an integer (" + what(i)() + ")");
    std::string error = sink(i, v.real, v.integer);
    if (!error.empty())
      fail_at(tag, error + " (value " + std::to_string(i) + " of DataArray '" + array_name + "')");
  }
}

MeshData VtuReader::read() {
  // Appended data may be raw bytes, which no XML parser accepts: the XML is parsed without it, and
  // the arrays read it from the original buffer by offset.
  std::string_view xml_text = bytes_;
  std::string cut;
  if (std::size_t ad = bytes_.find("<AppendedData"); ad != std::string_view::npos) {
    std::size_t gt = bytes_.find('>', ad);
    std::size_t us = gt == std::string_view::npos ? gt : bytes_.find('_', gt);
    std::size_t close = bytes_.rfind("</AppendedData");
    if (us == std::string_view::npos || close == std::string_view::npos || close < us)
      fail_at(ad, "<AppendedData> without its '_' marker and </AppendedData>");
    enc_.have_appended = true;
    enc_.appended = bytes_.substr(us + 1, close - us - 1);
    cut.reserve(us + 1 + bytes_.size() - close);
    cut.append(bytes_.substr(0, us + 1)).append(bytes_.substr(close));
    xml_text = cut;
  }
  pugi::xml_document doc;
  const pugi::xml_parse_result result =
      doc.load_buffer(xml_text.data(), xml_text.size(), pugi::parse_default, pugi::encoding_utf8);
  // On a parse error pugixml keeps what it read before the error: a wrong file type is named first.
  const pugi::xml_node vtk = doc.child("VTKFile");
  if (!vtk) {
    if (!result && result.status != pugi::status_no_document_element &&
        xml_text.find("<VTKFile") != xml_text.npos)
      fail_xml(result, xml_text);
    fail_at(0, "not a VTK XML file (no <VTKFile>)");
  }
  const std::string_view type = vtk.attribute("type").value();
  if (type != "UnstructuredGrid")
    fail_at(offset_of(vtk), "VTK file type " + quoted(type) + " is not supported (only UnstructuredGrid)");
  if (!result) fail_xml(result, xml_text);

  const std::string_view order = vtk.attribute("byte_order").value();
  if (!order.empty() && order != "LittleEndian" && order != "BigEndian")
    fail_at(offset_of(vtk), "byte_order " + quoted(order) + " is not LittleEndian or BigEndian");
  enc_.big_endian = order == "BigEndian";
  const std::string_view header = vtk.attribute("header_type").value();
  if (header == "UInt64")
    enc_.header_bytes = 8;
  else if (!header.empty() && header != "UInt32")
    fail_at(offset_of(vtk), "header_type " + quoted(header) + " is not supported (UInt32 or UInt64)");
  const std::string_view compressor = vtk.attribute("compressor").value();
  if (compressor == "vtkZLibDataCompressor")
    enc_.zlib = true;
  else if (!compressor.empty())
    fail_at(offset_of(vtk),
            "compressor " + quoted(compressor) + " is not supported (only vtkZLibDataCompressor, or none)");
  if (enc_.have_appended) {
    pugi::xml_node ad = vtk.child("AppendedData");
    const std::string_view encoding = ad.attribute("encoding").value();
    if (encoding == "base64")
      enc_.appended_base64 = true;
    else if (encoding != "raw")
      fail_at(offset_of(ad),
              "AppendedData encoding " + quoted(encoding) + " is not supported (raw or base64)");
  }

  const pugi::xml_node grid = vtk.child("UnstructuredGrid");
  const pugi::xml_node piece = grid.child("Piece");
  if (!piece) fail_at(bytes_.size(), "no <Piece> element");
  if (piece.next_sibling("Piece"))
    fail_at(offset_of(piece.next_sibling("Piece")), "more than one <Piece> is not supported");
  std::int64_t a = 0, b = 0;
  if (!parse_int(piece.attribute("NumberOfPoints").value(), a) || a < 0 ||
      a >= static_cast<std::int64_t>(no_index))
    fail_at(offset_of(piece), "<Piece> without a valid NumberOfPoints");
  if (!parse_int(piece.attribute("NumberOfCells").value(), b) || b < 0 ||
      b >= static_cast<std::int64_t>(no_index))
    fail_at(offset_of(piece), "<Piece> without a valid NumberOfCells");
  const auto n = static_cast<std::uint64_t>(a), m = static_cast<std::uint64_t>(b);

  // The arrays we read, by section and name; any other array is skipped. Two with the same role
  // are an error rather than a silent choice.
  auto find_array = [&](const char* section, const char* array_name) -> pugi::xml_node {
    pugi::xml_node found;
    for (pugi::xml_node s = piece.child(section); s; s = s.next_sibling(section))
      for (pugi::xml_node d = s.child("DataArray"); d; d = d.next_sibling("DataArray")) {
        if (array_name && std::string_view(d.attribute("Name").value()) != array_name) continue;
        if (found)
          fail_at(offset_of(d), "DataArray '" + std::string(d.attribute("Name").value()) + "' appears twice");
        found = d;
      }
    return found;
  };
  MeshData mesh;
  const pugi::xml_node points = find_array("Points", nullptr);
  if (!points) fail_at(bytes_.size(), "no <Points> array");
  if (std::string_view(points.attribute("NumberOfComponents").value()) != "3")
    fail_at(offset_of(points), "Points must have NumberOfComponents=\"3\"");
  mesh.points.xyz.resize(static_cast<std::size_t>(3 * n));
  values(points, 3 * n, Want::coordinate, [&](std::uint64_t i, double v, std::int64_t) {
    mesh.points.xyz[i] = v;
    return std::string();
  });

  const pugi::xml_node conn = find_array("Cells", "connectivity");
  const pugi::xml_node offsets = find_array("Cells", "offsets");
  const pugi::xml_node types = find_array("Cells", "types");
  if (m > 0 && (!conn || !offsets || !types))
    fail_at(bytes_.size(), "<Cells> needs DataArrays connectivity, offsets and types");
  mesh.tets.resize(static_cast<std::size_t>(m));
  if (m > 0) {
    values(conn, 4 * m, Want::integer, [&](std::uint64_t i, double, std::int64_t v) {
      if (v < 0 || static_cast<std::uint64_t>(v) >= n)
        return "vertex index " + std::to_string(v) + " out of range (" + std::to_string(n) + " points)";
      mesh.tets[i / 4][i % 4] = static_cast<Index>(v);
      return std::string();
    });
    values(offsets, m, Want::integer, [&](std::uint64_t i, double, std::int64_t v) {
      if (v != static_cast<std::int64_t>(4 * (i + 1)))
        return "cell " + std::to_string(i) + " has offset " + std::to_string(v) + ", expected " +
               std::to_string(4 * (i + 1)) + ": only tetrahedra (4 vertices each) are supported";
      return std::string();
    });
    values(types, m, Want::integer, [&](std::uint64_t i, double, std::int64_t v) {
      if (v != 10)
        return "cell " + std::to_string(i) + " has VTK cell type " + std::to_string(v) +
               ": only VTK_TETRA (10) is supported";
      return std::string();
    });
  }
  if (pugi::xml_node label = find_array("CellData", "label")) {
    mesh.labels.resize(static_cast<std::size_t>(m));
    values(label, m, Want::integer, [&](std::uint64_t i, double, std::int64_t v) {
      if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
        return "label " + std::to_string(v) + " out of range";
      mesh.labels[i] = static_cast<int>(v);
      return std::string();
    });
  }
  if (pugi::xml_node label = find_array("PointData", "label")) {
    mesh.points.labels.resize(static_cast<std::size_t>(n));
    values(label, n, Want::integer, [&](std::uint64_t i, double, std::int64_t v) {
      if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
        return "point label " + std::to_string(v) + " out of range";
      mesh.points.labels[i] = static_cast<std::int32_t>(v);
      return std::string();
    });
  }
  if (pugi::xml_node steiner = find_array("PointData", "steiner")) {
    mesh.points.steiner.resize(static_cast<std::size_t>(n));
    values(steiner, n, Want::integer, [&](std::uint64_t i, double, std::int64_t v) {
      if (v < 0 || v > 255) return "steiner flag " + std::to_string(v) + " is not a UInt8";
      mesh.points.steiner[i] = static_cast<std::uint8_t>(v);
      return std::string();
    });
  }
  return mesh;
}

}  // namespace

MeshData read_vtu(std::string_view name, std::string_view bytes, ReadReport* report) {
  return VtuReader(name, bytes, report).read();
}

}  // namespace molar::io::detail
