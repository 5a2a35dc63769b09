#pragma once
// A geoid grid read by hand, for checking heights against something that is not PROJ.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace semanticmesh::testing {

// EGM96 in 15' steps, from Debian's proj-data (a scripts/setup package).
inline const std::filesystem::path kEgm96Grid = "/usr/share/proj/egm96_15.gtx";
#define REQUIRE_EGM96_GRID()                                                \
  ASSERT_TRUE(std::filesystem::exists(::semanticmesh::testing::kEgm96Grid)) \
      << ::semanticmesh::testing::kEgm96Grid.string()                       \
      << " not found: run scripts/setup (package proj-data)"

// A GTX grid (NOAA's format: big-endian header of south-west corner and steps in degrees,
// rows and columns, then float32 rows from the south), bilinearly interpolated.
class GtxGrid {
 public:
  explicit GtxGrid(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    double header[4];
    for (double& h : header)
      h = big_endian<double>(in);
    lat0_ = header[0], lon0_ = header[1], dlat_ = header[2], dlon_ = header[3];
    rows_ = big_endian<int32_t>(in);
    cols_ = big_endian<int32_t>(in);
    values_.resize(static_cast<size_t>(rows_) * cols_);
    for (float& v : values_)
      v = big_endian<float>(in);
  }
  double at(double lat, double lon) const {
    double x = (lon - lon0_) / dlon_;
    x -= std::floor(x / cols_) * cols_;  // the grid wraps around the globe
    const double y = (lat - lat0_) / dlat_;
    const int c = static_cast<int>(x), r = static_cast<int>(y);
    const double fx = x - c, fy = y - r;
    const auto v = [&](int rr, int cc) { return double(values_[size_t(rr) * cols_ + cc % cols_]); };
    return (1 - fy) * ((1 - fx) * v(r, c) + fx * v(r, c + 1)) +
           fy * ((1 - fx) * v(r + 1, c) + fx * v(r + 1, c + 1));
  }

 private:
  template <class T>
  static T big_endian(std::ifstream& in) {
    unsigned char b[sizeof(T)];
    in.read(reinterpret_cast<char*>(b), sizeof b);
    std::reverse(b, b + sizeof b);
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  double lat0_ = 0, lon0_ = 0, dlat_ = 1, dlon_ = 1;
  int32_t rows_ = 0, cols_ = 0;
  std::vector<float> values_;
};

}  // namespace semanticmesh::testing
