// A small independent reader of the VTU files the recorder writes (test oracle,
// not part of the program): every <DataArray> of a VTK XML UnstructuredGrid file,
// ASCII or appended raw binary with vtkZLibDataCompressor blocks and UInt64
// headers, decoded to doubles. Keys: the array's Name, "Points" for the points.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace bc::test {

struct VtuContents {
  long point_count = 0;
  long cell_count = 0;
  bool compressed = false;  ///< the file declares vtkZLibDataCompressor
  std::map<std::string, std::vector<double>> arrays;
};

/// Throws std::runtime_error on anything it cannot decode.
VtuContents read_vtu(const std::filesystem::path& file);

}  // namespace bc::test
