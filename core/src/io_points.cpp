// Point cloud codec: PCD v0.7 (DATA ascii and binary), fields x y z and optionally intensity,
// rgb/rgba (packed as PCL does) and ring; other fields are skipped. Organized width/height kept.
// Written by hand because PCL is too heavy a dependency for the host core.
#include <saccade/host/io.hpp>

#include "io_detail.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace saccade::host {

using io_detail::fail;

namespace {

struct PcdField {
  std::string name;
  char type = 'F';     // F, I or U
  uint32_t size = 4;   // bytes per element
  uint32_t count = 1;  // elements
  uint32_t offset = 0; // byte offset in a binary point
  uint32_t column = 0; // first column in an ASCII line
};

[[noreturn]] void fail_at(const std::filesystem::path& path, size_t line, const std::string& m) {
  throw FileError(path.string() + ":" + std::to_string(line) + ": " + m);
}

std::vector<std::string> split_words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

uint32_t parse_count(const std::filesystem::path& path, size_t line, const std::string& key,
                     const std::string& word) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(word.c_str(), &end, 10);
  if (word.empty() || word[0] == '-' || *end != '\0' || errno != 0 || v > UINT32_MAX)
    fail_at(path, line, key + " value '" + word + "' is not a non-negative integer");
  return static_cast<uint32_t>(v);
}

// Reads one binary element as a double (ring, intensity, coordinates).
double binary_value(const uint8_t* p, char type, uint32_t size) {
  switch (type) {
    case 'F':
      if (size == 4) { float v; std::memcpy(&v, p, 4); return v; }
      { double v; std::memcpy(&v, p, 8); return v; }
    case 'I':
      if (size == 1) { int8_t v; std::memcpy(&v, p, 1); return v; }
      if (size == 2) { int16_t v; std::memcpy(&v, p, 2); return v; }
      if (size == 4) { int32_t v; std::memcpy(&v, p, 4); return v; }
      { int64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
    default:
      if (size == 1) { uint8_t v; std::memcpy(&v, p, 1); return v; }
      if (size == 2) { uint16_t v; std::memcpy(&v, p, 2); return v; }
      if (size == 4) { uint32_t v; std::memcpy(&v, p, 4); return v; }
      { uint64_t v; std::memcpy(&v, p, 8); return static_cast<double>(v); }
  }
}

// Packed color bits of an rgb/rgba element (PCL stores them in a float or a uint32).
uint32_t binary_color(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// ASCII rgb: PCL writes the packed value as an unsigned integer; older writers printed the float
// that has those bits.
bool ascii_color(const std::string& token, uint32_t& out) {
  char* end = nullptr;
  if (token.find_first_of(".eEnN") == std::string::npos) {
    errno = 0;
    const unsigned long long v = std::strtoull(token.c_str(), &end, 10);
    if (*end != '\0' || errno != 0 || v > UINT32_MAX) return false;
    out = static_cast<uint32_t>(v);
    return true;
  }
  const float f = std::strtof(token.c_str(), &end);
  if (*end != '\0') return false;
  std::memcpy(&out, &f, 4);
  return true;
}

struct PcdHeader {
  std::vector<PcdField> fields;
  uint32_t width = 0, height = 1, points = 0;
  bool has_width = false, has_points = false;
  std::string data;        // "ascii" or "binary"
  size_t data_offset = 0;  // first byte after the DATA line
  size_t data_line = 0;    // line number of the DATA line
  uint32_t point_size = 0; // binary bytes per point
  uint32_t columns = 0;    // ASCII values per point
};

PcdHeader parse_header(const std::filesystem::path& path, const std::string& text) {
  PcdHeader h;
  size_t pos = 0, line_no = 0;
  size_t fields_line = 0;
  std::vector<uint32_t> sizes, counts;
  std::vector<char> types;
  size_t sizes_line = 0, types_line = 0, counts_line = 0;
  while (pos < text.size()) {
    const size_t eol = text.find('\n', pos);
    std::string line = text.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    pos = eol == std::string::npos ? text.size() : eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto words = split_words(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string& key = words[0];
    const std::vector<std::string> values(words.begin() + 1, words.end());
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS") {
      fields_line = line_no;
      for (const auto& v : values) h.fields.push_back(PcdField{v});
    } else if (key == "SIZE") {
      sizes_line = line_no;
      for (const auto& v : values) sizes.push_back(parse_count(path, line_no, key, v));
    } else if (key == "TYPE") {
      types_line = line_no;
      for (const auto& v : values) {
        if (v.size() != 1 || (v[0] != 'F' && v[0] != 'I' && v[0] != 'U'))
          fail_at(path, line_no, "TYPE '" + v + "' is not F, I or U");
        types.push_back(v[0]);
      }
    } else if (key == "COUNT") {
      counts_line = line_no;
      for (const auto& v : values) counts.push_back(parse_count(path, line_no, key, v));
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (values.size() != 1) fail_at(path, line_no, key + " needs exactly one value");
      const uint32_t v = parse_count(path, line_no, key, values[0]);
      if (key == "WIDTH") h.width = v, h.has_width = true;
      if (key == "HEIGHT") h.height = v;
      if (key == "POINTS") h.points = v, h.has_points = true;
    } else if (key == "DATA") {
      if (values.size() != 1) fail_at(path, line_no, "DATA needs one value (ascii or binary)");
      h.data = values[0];
      h.data_offset = pos;
      h.data_line = line_no;
      if (h.data == "binary_compressed")
        fail_at(path, line_no,
                "DATA binary_compressed is not supported; save the cloud as binary or ascii");
      if (h.data != "ascii" && h.data != "binary")
        fail_at(path, line_no, "DATA '" + h.data + "' is not ascii or binary");
      break;
    } else {
      fail_at(path, line_no,
              "unknown header line '" + key +
                  "'; not a PCD file? (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, "
                  "HEIGHT, VIEWPOINT, POINTS, DATA)");
    }
  }
  if (h.data.empty()) fail(path, "no DATA line; not a PCD file");
  if (!fields_line) fail(path, "header has no FIELDS line");
  if (!sizes_line) fail(path, "header has no SIZE line");
  if (!types_line) fail(path, "header has no TYPE line");
  if (!h.has_width) fail(path, "header has no WIDTH line");
  const size_t n = h.fields.size();
  if (sizes.size() != n)
    fail_at(path, sizes_line, "SIZE has " + std::to_string(sizes.size()) +
                                  " entries; FIELDS has " + std::to_string(n));
  if (types.size() != n)
    fail_at(path, types_line, "TYPE has " + std::to_string(types.size()) +
                                  " entries; FIELDS has " + std::to_string(n));
  if (counts_line && counts.size() != n)
    fail_at(path, counts_line, "COUNT has " + std::to_string(counts.size()) +
                                   " entries; FIELDS has " + std::to_string(n));
  for (const char* required : {"x", "y", "z"}) {
    bool found = false;
    for (const auto& f : h.fields) found |= f.name == required;
    if (!found) fail_at(path, fields_line, std::string("FIELDS line missing ") + required);
  }
  for (size_t i = 0; i < n; ++i) {
    PcdField& f = h.fields[i];
    f.size = sizes[i];
    f.type = types[i];
    f.count = counts_line ? counts[i] : 1;
    const bool size_ok = f.type == 'F' ? (f.size == 4 || f.size == 8)
                                       : (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
    if (!size_ok)
      fail_at(path, sizes_line, "field '" + f.name + "' has SIZE " + std::to_string(f.size) +
                                    ", which TYPE " + f.type + " does not allow");
    const bool is_xyz = f.name == "x" || f.name == "y" || f.name == "z";
    if ((is_xyz || f.name == "intensity" || f.name == "ring" || f.name == "rgb" ||
         f.name == "rgba") &&
        f.count != 1)
      fail_at(path, counts_line, "field '" + f.name + "' must have COUNT 1, not " +
                                     std::to_string(f.count));
    if ((f.name == "rgb" || f.name == "rgba") && f.size != 4)
      fail_at(path, sizes_line, "field '" + f.name + "' must have SIZE 4 (packed color)");
    f.offset = h.point_size;
    f.column = h.columns;
    h.point_size += f.size * f.count;
    h.columns += f.count;
  }
  const uint64_t wh = static_cast<uint64_t>(h.width) * h.height;
  if (wh > UINT32_MAX)
    fail(path, "WIDTH x HEIGHT = " + std::to_string(h.width) + " x " + std::to_string(h.height) +
                   " is more points than a cloud can hold (4294967295)");
  if (!h.has_points) h.points = static_cast<uint32_t>(wh);
  if (wh != h.points)
    fail(path, "POINTS " + std::to_string(h.points) + " is not WIDTH x HEIGHT = " +
                   std::to_string(h.width) + " x " + std::to_string(h.height));
  if (h.points == 0) fail(path, "the cloud has no points");
  return h;
}

// Where each mapped field goes.
struct Mapping {
  const PcdField* x = nullptr;
  const PcdField* y = nullptr;
  const PcdField* z = nullptr;
  const PcdField* intensity = nullptr;
  const PcdField* color = nullptr;
  bool color_has_alpha = false;
  const PcdField* ring = nullptr;
};

void store_color(uint8_t* p, uint32_t packed, bool has_alpha) {
  p[0] = static_cast<uint8_t>(packed >> 16);  // r
  p[1] = static_cast<uint8_t>(packed >> 8);   // g
  p[2] = static_cast<uint8_t>(packed);        // b
  p[3] = has_alpha ? static_cast<uint8_t>(packed >> 24) : 255;
}

uint16_t ring_value(const std::filesystem::path& path, size_t line, double v) {
  if (!(v >= 0 && v <= 65535))
    fail_at(path, line, "ring value " + std::to_string(v) + " is outside [0, 65535]");
  return static_cast<uint16_t>(std::lround(v));
}

}  // namespace

PacketRef read_points(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path) {
  io_detail::require_readable(path);
  const std::string text = io_detail::read_all(path);
  const PcdHeader h = parse_header(path, text);

  Mapping m;
  for (const auto& f : h.fields) {
    if (f.name == "x") m.x = &f;
    if (f.name == "y") m.y = &f;
    if (f.name == "z") m.z = &f;
    if (f.name == "intensity") m.intensity = &f;
    if (f.name == "rgb" || f.name == "rgba") m.color = &f, m.color_has_alpha = f.name == "rgba";
    if (f.name == "ring") m.ring = &f;
  }
  uint32_t bits = 0;
  if (m.intensity) bits |= SACCADE_POINT_INTENSITY;
  if (m.color) bits |= SACCADE_POINT_RGB;
  if (m.ring) bits |= SACCADE_POINT_RING;

  // Check the data can hold the declared points before allocating for them.
  const size_t available = text.size() - h.data_offset;
  const uint64_t needed = static_cast<uint64_t>(h.points) * h.point_size;
  if (h.data == "binary" && available < needed)
    fail(path, "binary data truncated: expected " + std::to_string(needed) +
                   " bytes after the header, found " + std::to_string(available));
  // ASCII: each point takes at least one byte, so a file cannot make us allocate far more than
  // its own size.
  if (h.data == "ascii" && available < h.points)
    fail(path, "ascii data too short for " + std::to_string(h.points) + " points (" +
                   std::to_string(available) + " bytes)");

  PacketRef packet = packets.points(pool, h.width, h.height, bits);
  if (!packet) fail(path, "could not allocate " + std::to_string(h.points) + " points");
  saccade_points_t& pts = *packet.points();

  auto put_float = [](uint8_t* p, uint32_t off, double v) {
    const float f = static_cast<float>(v);
    std::memcpy(p + off, &f, 4);
  };

  if (h.data == "binary") {
    const auto* base = reinterpret_cast<const uint8_t*>(text.data()) + h.data_offset;
    for (uint32_t i = 0; i < h.points; ++i) {
      const uint8_t* src = base + static_cast<size_t>(i) * h.point_size;
      uint8_t* dst = pts.data + static_cast<size_t>(i) * pts.point_stride;
      put_float(dst, 0, binary_value(src + m.x->offset, m.x->type, m.x->size));
      put_float(dst, 4, binary_value(src + m.y->offset, m.y->type, m.y->size));
      put_float(dst, 8, binary_value(src + m.z->offset, m.z->type, m.z->size));
      if (m.intensity)
        put_float(dst, pts.offset_intensity,
                  binary_value(src + m.intensity->offset, m.intensity->type, m.intensity->size));
      if (m.color)
        store_color(dst + pts.offset_rgb, binary_color(src + m.color->offset), m.color_has_alpha);
      if (m.ring) {
        const uint16_t r = ring_value(path, h.data_line,
                                      binary_value(src + m.ring->offset, m.ring->type, m.ring->size));
        std::memcpy(dst + pts.offset_ring, &r, 2);
      }
    }
    return packet;
  }

  // ASCII: one point per non-empty line.
  size_t pos = h.data_offset, line_no = h.data_line;
  uint32_t i = 0;
  std::vector<std::string> tokens;
  while (pos < text.size() && i < h.points) {
    const size_t eol = text.find('\n', pos);
    const std::string line =
        text.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
    pos = eol == std::string::npos ? text.size() : eol + 1;
    ++line_no;
    tokens = split_words(line);
    if (tokens.empty()) continue;
    if (tokens.size() != h.columns)
      fail_at(path, line_no, "expected " + std::to_string(h.columns) + " values, found " +
                                 std::to_string(tokens.size()));
    auto number = [&](const PcdField& f) {
      const std::string& t = tokens[f.column];
      char* end = nullptr;
      const double v = std::strtod(t.c_str(), &end);
      if (t.empty() || *end != '\0')
        fail_at(path, line_no, "field '" + f.name + "' value '" + t + "' is not a number");
      return v;
    };
    uint8_t* dst = pts.data + static_cast<size_t>(i) * pts.point_stride;
    put_float(dst, 0, number(*m.x));
    put_float(dst, 4, number(*m.y));
    put_float(dst, 8, number(*m.z));
    if (m.intensity) put_float(dst, pts.offset_intensity, number(*m.intensity));
    if (m.color) {
      uint32_t packed = 0;
      if (!ascii_color(tokens[m.color->column], packed))
        fail_at(path, line_no, "field '" + m.color->name + "' value '" +
                                   tokens[m.color->column] + "' is not a packed color");
      store_color(dst + pts.offset_rgb, packed, m.color_has_alpha);
    }
    if (m.ring) {
      const uint16_t r = ring_value(path, line_no, number(*m.ring));
      std::memcpy(dst + pts.offset_ring, &r, 2);
    }
    ++i;
  }
  if (i < h.points)
    fail(path, "expected " + std::to_string(h.points) + " points, found " + std::to_string(i));
  return packet;
}

void write_points(const saccade_points_t& pts, const std::filesystem::path& path, bool ascii) {
  if (pts.count == 0) fail(path, "cannot write a cloud with no points");
  if (!pts.data) fail(path, "point cloud has no data");
  if (static_cast<uint64_t>(pts.width) * pts.height != pts.count)
    fail(path, "point cloud count " + std::to_string(pts.count) + " is not width x height = " +
                   std::to_string(pts.width) + " x " + std::to_string(pts.height));
  const bool has_i = pts.fields & SACCADE_POINT_INTENSITY;
  const bool has_rgb = pts.fields & SACCADE_POINT_RGB;
  const bool has_ring = pts.fields & SACCADE_POINT_RING;

  std::string fields = "x y z", sizes = "4 4 4", types = "F F F", counts = "1 1 1";
  if (has_i) fields += " intensity", sizes += " 4", types += " F", counts += " 1";
  if (has_rgb) fields += " rgb", sizes += " 4", types += " F", counts += " 1";
  if (has_ring) fields += " ring", sizes += " 2", types += " U", counts += " 1";

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, "cannot open for writing");
  out << "# .PCD v0.7 - Point Cloud Data file format\n"
      << "VERSION 0.7\n"
      << "FIELDS " << fields << "\nSIZE " << sizes << "\nTYPE " << types << "\nCOUNT " << counts
      << "\nWIDTH " << pts.width << "\nHEIGHT " << pts.height
      << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << pts.count << "\nDATA "
      << (ascii ? "ascii" : "binary") << "\n";

  auto packed_color = [&](const uint8_t* p) {
    const uint8_t* c = p + pts.offset_rgb;
    return static_cast<uint32_t>(c[2]) | static_cast<uint32_t>(c[1]) << 8 |
           static_cast<uint32_t>(c[0]) << 16 | static_cast<uint32_t>(c[3]) << 24;
  };
  std::string buffer;
  char num[64];
  auto put_ascii_float = [&](float v) {
    if (std::isnan(v))
      buffer += "nan";
    else {
      std::snprintf(num, sizeof num, "%.9g", static_cast<double>(v));
      buffer += num;
    }
  };
  for (uint32_t i = 0; i < pts.count; ++i) {
    const uint8_t* p = pts.data + static_cast<size_t>(i) * pts.point_stride;
    float xyz[3], intensity = 0;
    std::memcpy(xyz, p, 12);
    if (has_i) std::memcpy(&intensity, p + pts.offset_intensity, 4);
    const uint32_t color = has_rgb ? packed_color(p) : 0;
    uint16_t ring = 0;
    if (has_ring) std::memcpy(&ring, p + pts.offset_ring, 2);
    if (ascii) {
      for (int k = 0; k < 3; ++k) {
        if (k) buffer += ' ';
        put_ascii_float(xyz[k]);
      }
      if (has_i) buffer += ' ', put_ascii_float(intensity);
      if (has_rgb) buffer += ' ' + std::to_string(color);
      if (has_ring) buffer += ' ' + std::to_string(ring);
      buffer += '\n';
    } else {
      buffer.append(reinterpret_cast<const char*>(xyz), 12);
      if (has_i) buffer.append(reinterpret_cast<const char*>(&intensity), 4);
      if (has_rgb) buffer.append(reinterpret_cast<const char*>(&color), 4);
      if (has_ring) buffer.append(reinterpret_cast<const char*>(&ring), 2);
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  if (!out) fail(path, "write failed");
}

}  // namespace saccade::host
