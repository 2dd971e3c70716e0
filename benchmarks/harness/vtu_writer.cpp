#include "benchmarks/harness/vtu_writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace bc {
namespace {

/// Uncompressed bytes per zlib block (VTK's own writers use 32 KiB).
constexpr std::size_t kBlockBytes = 1 << 15;

const char* type_name(VtuType type) {
  switch (type) {
    case VtuType::float64: return "Float64";
    case VtuType::int64: return "Int64";
    case VtuType::int32: return "Int32";
    case VtuType::uint8: return "UInt8";
  }
  return "Float64";
}

template <class T>
void append_raw(std::string& bytes, T value) {
  char buffer[sizeof(T)];
  std::memcpy(buffer, &value, sizeof(T));
  bytes.append(buffer, sizeof(T));
}

/// The array's values in its declared binary type.
std::string raw_bytes(const VtuArray& array) {
  std::string bytes;
  switch (array.type) {
    case VtuType::float64:
      bytes.reserve(array.reals.size() * sizeof(double));
      for (double value : array.reals) append_raw(bytes, value);
      break;
    case VtuType::int64:
      bytes.reserve(array.integers.size() * sizeof(std::int64_t));
      for (std::int64_t value : array.integers) append_raw(bytes, value);
      break;
    case VtuType::int32:
      bytes.reserve(array.integers.size() * sizeof(std::int32_t));
      for (std::int64_t value : array.integers) append_raw(bytes, static_cast<std::int32_t>(value));
      break;
    case VtuType::uint8:
      bytes.reserve(array.integers.size());
      for (std::int64_t value : array.integers) append_raw(bytes, static_cast<std::uint8_t>(value));
      break;
  }
  return bytes;
}

/// One deflate state for all blocks of a file: initialising zlib allocates and
/// clears about 300 KB, which per block cost more than compressing it.
class BlockCompressor {
 public:
  BlockCompressor() {
    if (deflateInit(&stream_, Z_BEST_SPEED) != Z_OK) {
      throw std::runtime_error("zlib deflateInit failed");
    }
    buffer_.resize(deflateBound(&stream_, kBlockBytes));
  }
  ~BlockCompressor() { deflateEnd(&stream_); }
  BlockCompressor(const BlockCompressor&) = delete;
  BlockCompressor& operator=(const BlockCompressor&) = delete;

  /// Header and zlib blocks of one array (see the file comment of vtu_writer.hpp).
  void append(const std::string& raw, std::string& out) {
    const std::size_t block_count = (raw.size() + kBlockBytes - 1) / kBlockBytes;
    const std::size_t last_block =
        raw.size() - (block_count == 0 ? 0 : (block_count - 1) * kBlockBytes);
    const std::size_t header_at = out.size();
    append_raw(out, static_cast<std::uint64_t>(block_count));
    append_raw(out, static_cast<std::uint64_t>(kBlockBytes));
    append_raw(out, static_cast<std::uint64_t>(last_block));
    out.append(8 * block_count, '\0');  // compressed sizes, filled below
    for (std::size_t b = 0; b < block_count; ++b) {
      const std::size_t begin = b * kBlockBytes;
      const std::size_t length = std::min(kBlockBytes, raw.size() - begin);
      if (deflateReset(&stream_) != Z_OK) throw std::runtime_error("zlib deflateReset failed");
      stream_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data() + begin));
      stream_.avail_in = static_cast<uInt>(length);
      stream_.next_out = buffer_.data();
      stream_.avail_out = static_cast<uInt>(buffer_.size());
      const int status = deflate(&stream_, Z_FINISH);
      if (status != Z_STREAM_END) {
        throw std::runtime_error("zlib deflate failed with status " + std::to_string(status));
      }
      const std::uint64_t written = buffer_.size() - stream_.avail_out;
      std::memcpy(out.data() + header_at + 24 + 8 * b, &written, 8);
      out.append(reinterpret_cast<const char*>(buffer_.data()), written);
    }
  }

 private:
  z_stream stream_{};
  std::vector<Bytef> buffer_;
};

void append_number(std::string& out, double value, int digits) {
  char buffer[40];
  const int length = std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  out.append(buffer, static_cast<std::size_t>(length));
}

void append_ascii_values(std::string& out, const VtuArray& array, int digits) {
  const std::size_t count = array.size();
  const std::size_t per_line = static_cast<std::size_t>(std::max(array.components, 1));
  for (std::size_t i = 0; i < count; ++i) {
    if (array.type == VtuType::float64) {
      append_number(out, array.reals[i], digits);
    } else {
      out += std::to_string(array.integers[i]);
    }
    out += (i + 1) % per_line == 0 ? '\n' : ' ';
  }
}

class Serialiser {
 public:
  Serialiser(VtuEncoding encoding, int digits) : encoding_(encoding), digits_(digits) {}

  void array(std::string& out, const VtuArray& array) {
    out += "<DataArray type=\"";
    out += type_name(array.type);
    out += '"';
    if (!array.name.empty()) out += " Name=\"" + array.name + '"';
    if (array.components != 1) {
      out += " NumberOfComponents=\"" + std::to_string(array.components) + '"';
    }
    if (encoding_ == VtuEncoding::ascii) {
      out += " format=\"ascii\">\n";
      append_ascii_values(out, array, digits_);
      out += "</DataArray>\n";
      return;
    }
    out += " format=\"appended\" offset=\"" + std::to_string(appended_.size()) + "\"/>\n";
    compressor_.append(raw_bytes(array), appended_);
  }

  const std::string& appended() const { return appended_; }

 private:
  VtuEncoding encoding_;
  int digits_;
  std::string appended_;
  BlockCompressor compressor_;
};

void check_size(const VtuArray& array, long count, const char* what) {
  const std::size_t expected =
      static_cast<std::size_t>(count) * static_cast<std::size_t>(array.components);
  if (array.size() != expected) {
    throw std::invalid_argument("VTU array \"" + array.name + "\" has " +
                                std::to_string(array.size()) + " values, expected " +
                                std::to_string(expected) + " (" + what + ")");
  }
}

}  // namespace

std::string serialise_vtu(const VtuDocument& document, VtuEncoding encoding, int digits) {
  check_size(document.points, document.point_count, "3 per point");
  check_size(document.offsets, document.cell_count, "one per cell");
  check_size(document.types, document.cell_count, "one per cell");
  for (const VtuArray& array : document.point_data)
    check_size(array, document.point_count, "per point");
  for (const VtuArray& array : document.cell_data)
    check_size(array, document.cell_count, "per cell");

  Serialiser serialiser(encoding, digits);
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\"";
  if (encoding == VtuEncoding::appended_zlib) out += " compressor=\"vtkZLibDataCompressor\"";
  out += ">\n<UnstructuredGrid>\n";
  out += "<Piece NumberOfPoints=\"" + std::to_string(document.point_count) + "\" NumberOfCells=\"" +
         std::to_string(document.cell_count) + "\">\n";
  out += "<PointData>\n";
  for (const VtuArray& array : document.point_data) serialiser.array(out, array);
  out += "</PointData>\n<CellData>\n";
  for (const VtuArray& array : document.cell_data) serialiser.array(out, array);
  out += "</CellData>\n<Points>\n";
  serialiser.array(out, document.points);
  out += "</Points>\n<Cells>\n";
  serialiser.array(out, document.connectivity);
  serialiser.array(out, document.offsets);
  serialiser.array(out, document.types);
  out += "</Cells>\n</Piece>\n</UnstructuredGrid>\n";
  if (encoding == VtuEncoding::appended_zlib) {
    out += "<AppendedData encoding=\"raw\">\n_";
    out += serialiser.appended();
    out += "\n</AppendedData>\n";
  }
  out += "</VTKFile>\n";
  return out;
}

}  // namespace bc
