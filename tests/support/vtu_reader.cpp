#include "tests/support/vtu_reader.hpp"

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bc::test {
namespace {

std::string attribute(const std::string& tag, const std::string& name) {
  const std::string key = " " + name + "=\"";
  const std::size_t begin = tag.find(key);
  if (begin == std::string::npos) return "";
  const std::size_t value = begin + key.size();
  return tag.substr(value, tag.find('"', value) - value);
}

std::uint64_t word_at(const std::string& bytes, std::size_t position) {
  if (position + 8 > bytes.size()) throw std::runtime_error("VTU: truncated binary header");
  std::uint64_t word = 0;
  std::memcpy(&word, bytes.data() + position, 8);
  return word;
}

/// Uncompressed bytes of the appended array whose header starts at `position`.
std::string inflate_array(const std::string& bytes, std::size_t position) {
  const std::uint64_t blocks = word_at(bytes, position);
  const std::uint64_t block_size = word_at(bytes, position + 8);
  const std::uint64_t last_block = word_at(bytes, position + 16);
  std::size_t data = position + 24 + 8 * blocks;
  std::string out;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t compressed = word_at(bytes, position + 24 + 8 * b);
    uLongf size = static_cast<uLongf>(b + 1 == blocks ? last_block : block_size);
    std::string block(size, '\0');
    if (data + compressed > bytes.size()) throw std::runtime_error("VTU: truncated zlib block");
    if (uncompress(reinterpret_cast<Bytef*>(block.data()), &size,
                   reinterpret_cast<const Bytef*>(bytes.data() + data),
                   static_cast<uLong>(compressed)) != Z_OK) {
      throw std::runtime_error("VTU: zlib block does not decompress");
    }
    out.append(block.data(), size);
    data += compressed;
  }
  return out;
}

template <class T>
void decode_as(const std::string& raw, std::vector<double>& values) {
  if (raw.size() % sizeof(T) != 0) throw std::runtime_error("VTU: array size not a multiple");
  for (std::size_t i = 0; i < raw.size(); i += sizeof(T)) {
    T value;
    std::memcpy(&value, raw.data() + i, sizeof(T));
    values.push_back(static_cast<double>(value));
  }
}

std::vector<double> decode(const std::string& raw, const std::string& type) {
  std::vector<double> values;
  if (type == "Float64") {
    decode_as<double>(raw, values);
  } else if (type == "Int64") {
    decode_as<std::int64_t>(raw, values);
  } else if (type == "Int32") {
    decode_as<std::int32_t>(raw, values);
  } else if (type == "UInt8") {
    decode_as<std::uint8_t>(raw, values);
  } else {
    throw std::runtime_error("VTU: unsupported type " + type);
  }
  return values;
}

}  // namespace

VtuContents read_vtu(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("VTU: cannot open " + file.string());
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();

  VtuContents contents;
  const std::size_t appended_tag = bytes.find("<AppendedData");
  const std::string xml = bytes.substr(0, appended_tag);
  std::size_t appended_base = std::string::npos;
  if (appended_tag != std::string::npos) {
    appended_base = bytes.find('_', appended_tag);
    if (appended_base == std::string::npos) throw std::runtime_error("VTU: no '_' in AppendedData");
    ++appended_base;
  }
  contents.compressed = xml.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos;
  const std::size_t piece = xml.find("<Piece ");
  if (piece == std::string::npos) throw std::runtime_error("VTU: no <Piece>");
  const std::string piece_tag = xml.substr(piece, xml.find('>', piece) - piece);
  contents.point_count = std::stol(attribute(piece_tag, "NumberOfPoints"));
  contents.cell_count = std::stol(attribute(piece_tag, "NumberOfCells"));

  std::size_t cursor = 0;
  while ((cursor = xml.find("<DataArray", cursor)) != std::string::npos) {
    const std::size_t tag_end = xml.find('>', cursor);
    const std::string tag = xml.substr(cursor, tag_end - cursor + 1);
    std::string name = attribute(tag, "Name");
    if (name.empty()) name = "Points";
    const std::string type = attribute(tag, "type");
    const std::string format = attribute(tag, "format");
    std::vector<double> values;
    if (format == "ascii") {
      const std::size_t close = xml.find("</DataArray>", tag_end);
      std::istringstream text(xml.substr(tag_end + 1, close - tag_end - 1));
      double value = 0.0;
      while (text >> value) values.push_back(value);
    } else if (format == "appended") {
      if (!contents.compressed || appended_base == std::string::npos) {
        throw std::runtime_error("VTU: appended array without zlib appended data");
      }
      values =
          decode(inflate_array(bytes, appended_base + std::stoull(attribute(tag, "offset"))), type);
    } else {
      throw std::runtime_error("VTU: unsupported format " + format);
    }
    contents.arrays[name] = std::move(values);
    cursor = tag_end;
  }
  return contents;
}

}  // namespace bc::test
