// A VTK XML UnstructuredGrid (.vtu) document: points, cells and named point and
// cell arrays, serialised either as ASCII or as appended raw binary compressed with
// zlib (vtkZLibDataCompressor, UInt64 headers), the format ParaView reads fastest
// and the one the harness writes by default (docs/harness.md, "ParaView output").
//
// Binary layout of each array in <AppendedData encoding="raw">: a header of UInt64
// words [block count, uncompressed block size, uncompressed size of the last
// block, compressed size of each block…] followed by the zlib streams of the
// blocks; the DataArray's `offset` is the header's byte position after the '_'
// that opens the appended section. Values are written in the machine's byte order,
// which the file declares (little-endian on every platform the project builds on).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bc {

enum class VtuEncoding { ascii, appended_zlib };

enum class VtuType { float64, int64, int32, uint8 };

struct VtuArray {
  std::string name;  ///< empty for the points and the cell arrays of <Cells>
  VtuType type = VtuType::float64;
  int components = 1;
  std::vector<double> reals;           ///< values of a float64 array
  std::vector<std::int64_t> integers;  ///< values of an integer array
  std::size_t size() const { return type == VtuType::float64 ? reals.size() : integers.size(); }
};

struct VtuDocument {
  long point_count = 0;
  long cell_count = 0;
  VtuArray points{"", VtuType::float64, 3, {}, {}};
  VtuArray connectivity{"connectivity", VtuType::int64, 1, {}, {}};
  VtuArray offsets{"offsets", VtuType::int64, 1, {}, {}};
  VtuArray types{"types", VtuType::uint8, 1, {}, {}};
  std::vector<VtuArray> point_data;
  std::vector<VtuArray> cell_data;
};

/// The file's text (ASCII: numbers with `digits` significant digits) or bytes.
/// Throws std::runtime_error if zlib fails and std::invalid_argument if an array's
/// size is not its components times the point or cell count.
std::string serialise_vtu(const VtuDocument& document, VtuEncoding encoding, int digits);

}  // namespace bc
