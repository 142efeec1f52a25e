// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#include "motionslam/io/ply.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "motionslam/core/atomic_file.h"
#include "motionslam/core/error.h"
#include "motionslam/core/file_limits.h"

namespace motionslam {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(const std::string& t, Type& out) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::Int8},      {"int8", Type::Int8},       {"uchar", Type::UInt8},
      {"uint8", Type::UInt8},    {"short", Type::Int16},     {"int16", Type::Int16},
      {"ushort", Type::UInt16},  {"uint16", Type::UInt16},   {"int", Type::Int32},
      {"int32", Type::Int32},    {"uint", Type::UInt32},     {"uint32", Type::UInt32},
      {"float", Type::Float32},  {"float32", Type::Float32}, {"double", Type::Float64},
      {"float64", Type::Float64}};
  for (const auto& [n, ty] : names)
    if (t == n) {
      out = ty;
      return true;
    }
  return false;
}

size_t type_size(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8:
      return 1;
    case Type::Int16:
    case Type::UInt16:
      return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32:
      return 4;
    case Type::Float64:
      return 8;
  }
  return 0;
}

double read_binary(const char* p, Type t) {
  switch (t) {
    case Type::Int8:
      return *reinterpret_cast<const int8_t*>(p);
    case Type::UInt8:
      return *reinterpret_cast<const uint8_t*>(p);
    case Type::Int16: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case Type::UInt16: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case Type::Int32: {
      int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case Type::UInt32: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case Type::Float32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case Type::Float64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
  }
  return 0;
}

struct Property {
  std::string name;
  Type type;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> props;
  bool has_list = false;
};

}  // namespace

PointCloud read_ply(const std::string& path) {
  const uint64_t file_size = checked_file_size(path, uint64_t(4) << 30, "PLY file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error::at(path, 0, "cannot open PLY file");
  std::string line;
  int line_no = 0;
  auto next_line = [&]() -> bool {
    if (!std::getline(in, line)) return false;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line() || line != "ply") throw Error::at(path, 1, "not a PLY file (no 'ply' magic)");
  bool ascii = false;
  std::vector<Element> elements;
  bool header_done = false;
  while (next_line()) {
    std::istringstream ss(line);
    std::string word;
    ss >> word;
    if (word == "format") {
      std::string fmt;
      ss >> fmt;
      if (fmt == "ascii") {
        ascii = true;
      } else if (fmt != "binary_little_endian") {
        throw Error::at(path, line_no, cat("unsupported PLY format '", fmt, "'"));
      }
    } else if (word == "element") {
      Element e;
      long long n = -1;
      ss >> e.name >> n;
      if (e.name.empty() || n < 0) throw Error::at(path, line_no, "bad element line");
      e.count = static_cast<size_t>(n);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw Error::at(path, line_no, "property before any element");
      std::string t;
      ss >> t;
      if (t == "list") {
        elements.back().has_list = true;
        continue;
      }
      Property p;
      ss >> p.name;
      if (!parse_type(t, p.type))
        throw Error::at(path, line_no, cat("unknown property type '", t, "'"));
      elements.back().props.push_back(p);
    } else if (word == "end_header") {
      header_done = true;
      break;
    } else if (word != "comment" && word != "obj_info" && !word.empty()) {
      throw Error::at(path, line_no, cat("unexpected header line '", line, "'"));
    }
  }
  if (!header_done) throw Error::at(path, line_no, "PLY header has no end_header");
  if (elements.empty() || elements.front().name != "vertex")
    throw Error::at(path, 0, "the first PLY element must be 'vertex'");
  const Element& v = elements.front();
  if (v.has_list)
    throw Error::at(path, 0, "list properties in the vertex element are not supported");
  int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1, il = -1;
  for (int i = 0; i < static_cast<int>(v.props.size()); ++i) {
    const std::string& n = v.props[i].name;
    if (n == "x") ix = i;
    if (n == "y") iy = i;
    if (n == "z") iz = i;
    if (n == "red" || n == "r") ir = i;
    if (n == "green" || n == "g") ig = i;
    if (n == "blue" || n == "b") ib = i;
    if (n == "label") il = i;
  }
  if (ix < 0 || iy < 0 || iz < 0) throw Error::at(path, 0, "vertex element has no x, y and z");
  const bool has_rgb = ir >= 0 && ig >= 0 && ib >= 0;
  // Guard against absurd counts before allocating (a corrupt header must not exhaust memory).
  size_t row_bytes = 0;
  for (const auto& p : v.props) row_bytes += type_size(p.type);
  if (!ascii && v.count > file_size / std::max<size_t>(row_bytes, 1))
    throw Error::at(
        path, 0,
        cat("header announces ", v.count, " vertices but the file has only ", file_size, " bytes"));
  if (ascii && v.count > file_size / 2)
    throw Error::at(path, 0,
                    cat("header announces ", v.count, " vertices, more than the file can hold"));

  PointCloud cloud;
  cloud.xyz.resize(v.count);
  if (has_rgb) cloud.rgb.resize(v.count);
  if (il >= 0) cloud.label.resize(v.count);
  std::vector<double> vals(v.props.size());
  std::vector<char> row(row_bytes);
  for (size_t k = 0; k < v.count; ++k) {
    if (ascii) {
      if (!next_line())
        throw Error::at(path, line_no, cat("file ends after ", k, " of ", v.count, " vertices"));
      std::istringstream ss(line);
      for (size_t j = 0; j < vals.size(); ++j) {
        std::string tok;
        if (!(ss >> tok))
          throw Error::at(path, line_no,
                          cat("vertex line has fewer than ", vals.size(), " values"));
        char* end = nullptr;
        vals[j] = std::strtod(tok.c_str(), &end);
        if (end != tok.c_str() + tok.size())
          throw Error::at(path, line_no, cat("'", tok, "' is not a number"));
      }
    } else {
      if (!in.read(row.data(), static_cast<std::streamsize>(row_bytes)))
        throw Error::at(path, 0,
                        cat("file ends after ", k, " of ", v.count, " vertices (truncated)"));
      size_t off = 0;
      for (size_t j = 0; j < vals.size(); ++j) {
        vals[j] = read_binary(row.data() + off, v.props[j].type);
        off += type_size(v.props[j].type);
      }
    }
    // Every value must fit the type it is stored in (a conversion out of range is undefined).
    // Coordinates may be NaN or infinite (tools write NaN for invalid points of organised
    // clouds): those convert to float; a finite value beyond float's range does not.
    const auto value = [&](int j, double lo, double hi, const char* what, bool nonfinite = false) {
      const double x = vals[j];
      if (nonfinite && !std::isfinite(x)) return x;
      if (!(x >= lo && x <= hi))
        throw Error::at(path, ascii ? line_no : 0,
                        cat("vertex ", k, ": ", what, " ", x, " is outside [", lo, ", ", hi, "]"));
      return x;
    };
    constexpr double kF = std::numeric_limits<float>::max();
    cloud.xyz[k] = Eigen::Vector3f(static_cast<float>(value(ix, -kF, kF, "x", true)),
                                   static_cast<float>(value(iy, -kF, kF, "y", true)),
                                   static_cast<float>(value(iz, -kF, kF, "z", true)));
    if (has_rgb)
      cloud.rgb[k] = {static_cast<uint8_t>(value(ir, 0, 255, "red")),
                      static_cast<uint8_t>(value(ig, 0, 255, "green")),
                      static_cast<uint8_t>(value(ib, 0, 255, "blue"))};
    if (il >= 0)
      cloud.label[k] = static_cast<int32_t>(value(il, std::numeric_limits<int32_t>::min(),
                                                  std::numeric_limits<int32_t>::max(), "label"));
  }
  return cloud;
}

void write_ply(const std::string& path, const PointCloud& cloud, const std::string& comment) {
  const bool rgb = !cloud.rgb.empty(), label = !cloud.label.empty();
  if ((rgb && cloud.rgb.size() != cloud.size()) || (label && cloud.label.size() != cloud.size()))
    throw Error::at(path, 0, "point cloud colours/labels do not match its number of points");
  std::string out = "ply\nformat binary_little_endian 1.0\n";
  if (!comment.empty()) out += "comment " + comment + "\n";
  out += cat("element vertex ", cloud.size(),
             "\nproperty float x\nproperty float y\nproperty float z\n");
  if (rgb) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (label) out += "property int label\n";
  out += "end_header\n";
  const size_t row = 12 + (rgb ? 3 : 0) + (label ? 4 : 0);
  const size_t head = out.size();
  out.resize(head + row * cloud.size());
  char* p = out.data() + head;
  for (size_t i = 0; i < cloud.size(); ++i) {
    std::memcpy(p, cloud.xyz[i].data(), 12);
    p += 12;
    if (rgb) {
      std::memcpy(p, cloud.rgb[i].data(), 3);
      p += 3;
    }
    if (label) {
      std::memcpy(p, &cloud.label[i], 4);
      p += 4;
    }
  }
  write_text_atomically(path, out);
}

}  // namespace motionslam
