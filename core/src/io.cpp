// File codecs: dispatch by port type and extension, the formats table, raw blobs for
// third-party types. The codecs themselves are in io_image.cpp, io_audio.cpp, io_points.cpp and
// io_json.cpp.
#include <saccade/host/io.hpp>

#include "io_detail.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

namespace saccade::host {

namespace io_detail {

void require_readable(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) fail(path, "no such file");
  if (std::filesystem::is_directory(status)) fail(path, "is a directory, not a file");
}

std::string read_all(const std::filesystem::path& path) {
  require_readable(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open for reading");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void copy_name(char* dst, size_t size, const std::string& src) {
  const size_t n = std::min(size - 1, src.size());
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

}  // namespace io_detail

using io_detail::fail;
using io_detail::has_extension;

namespace {

bool is_image_read_ext(const std::filesystem::path& p) {
  return has_extension(p, {"png", "jpg", "jpeg", "bmp", "ppm", "pgm", "pnm", "tif", "tiff", "exr"});
}
bool is_audio_read_ext(const std::filesystem::path& p) {
  return has_extension(p, {"wav", "flac", "ogg", "oga", "aiff", "aif", "au", "caf", "w64"});
}

std::string expected_extensions(const std::string& type) {
  for (const FileFormat& f : file_formats())
    if (type == f.type) return f.extensions;
  return "any";
}

PacketRef read_blob(PacketFactory& packets, uint64_t pool, const std::string& type,
                    const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open for reading");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() > UINT32_MAX) fail(path, "too large for a blob (more than 4 GiB)");
  PacketRef p = packets.blob(pool, type, static_cast<uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(p.blob()->data, bytes.data(), bytes.size());
  return p;
}

void write_blob(const saccade_blob_t& blob, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, "cannot open for writing");
  out.write(reinterpret_cast<const char*>(blob.data), blob.size);
  if (!out) fail(path, "write failed");
}

}  // namespace

const std::vector<FileFormat>& file_formats() {
  static const std::vector<FileFormat> formats = {
      {SACCADE_TYPE_IMAGE, "png jpg jpeg bmp ppm pgm pnm tif tiff exr",
       "8-bit gray -> GRAY8, 8-bit color -> BGR8 (or RGB8/GRAY8 when the port wants it), "
       "16-bit gray PNG/PGM/TIFF -> DEPTH16 (or GRAY16), 32-bit float TIFF/EXR -> GRAY32F (or "
       "DEPTH32F). Float images are written only to tif/tiff/exr."},
      {SACCADE_TYPE_AUDIO, "wav flac ogg oga aiff aif au caf w64",
       "read with libsndfile as float32 interleaved; written as 32-bit float WAV (wav only)"},
      {SACCADE_TYPE_POINTS, "pcd",
       "PCD v0.7 ASCII or binary, fields x y z [intensity] [rgb|rgba] [ring]; organized "
       "width/height kept; written binary"},
      {SACCADE_TYPE_OBJECTS, "json",
       R"({"objects": [{"id": 1, "label": "person", "score": 0.9, "box": [x, y, w, h], )"
       R"("position": [x, y, z], "attributes": {"attention": 0.5}}]})"},
      {SACCADE_TYPE_VECTOR, "json", R"({"values": [0.1, 0.2], "names": ["pan", "tilt"]} or [0.1, 0.2])"},
      {SACCADE_TYPE_TEXT, "txt json",
       R"(.txt: the file's UTF-8 text, one trailing newline dropped; .json: {"text": "..."} or "...")"},
      {"(other)", "any", "the file's bytes, as a blob"},
  };
  return formats;
}

bool can_read(const std::string& type, const std::filesystem::path& path) {
  if (type == SACCADE_TYPE_IMAGE) return is_image_read_ext(path);
  if (type == SACCADE_TYPE_AUDIO) return is_audio_read_ext(path);
  if (type == SACCADE_TYPE_POINTS) return has_extension(path, {"pcd"});
  if (type == SACCADE_TYPE_OBJECTS || type == SACCADE_TYPE_VECTOR)
    return has_extension(path, {"json"});
  if (type == SACCADE_TYPE_TEXT) return has_extension(path, {"txt", "json"});
  return true;
}

bool can_write(const std::string& type, const std::filesystem::path& path) {
  if (type == SACCADE_TYPE_AUDIO) return has_extension(path, {"wav"});
  return can_read(type, path);
}

PacketRef read_packet(PacketFactory& packets, uint64_t pool, const saccade_port_desc_t& port,
                      const std::filesystem::path& path) {
  const std::string type = port.type ? port.type : "";
  const std::string port_name = port.name ? port.name : "";
  if (!can_read(type, path))
    fail(path, "port '" + port_name + "' takes " + type + "; expected a file ending in " +
                   expected_extensions(type));
  io_detail::require_readable(path);
  try {
    if (type == SACCADE_TYPE_IMAGE) {
      std::span<const int32_t> accepted;
      if (port.formats && port.format_count) accepted = {port.formats, port.format_count};
      return read_image(packets, pool, path, accepted, port_name);
    }
    if (type == SACCADE_TYPE_AUDIO) return read_audio(packets, pool, path);
    if (type == SACCADE_TYPE_POINTS) return read_points(packets, pool, path);
    if (type == SACCADE_TYPE_OBJECTS) return read_objects(packets, pool, path);
    if (type == SACCADE_TYPE_VECTOR) return read_vector(packets, pool, path);
    if (type == SACCADE_TYPE_TEXT) return read_text(packets, pool, path);
    return read_blob(packets, pool, type, path);
  } catch (const std::invalid_argument& e) {  // the packet factory refusing a size
    fail(path, e.what());
  }
}

void write_packet(const saccade_packet_t& packet, const std::filesystem::path& path,
                  const WriteOptions& options) {
  const std::string type = packet.type ? packet.type : "";
  if (!can_write(type, path))
    fail(path, "cannot write " + type + " here; expected a file ending in " +
                   (type == SACCADE_TYPE_AUDIO ? std::string("wav") : expected_extensions(type)));
  if (!packet.payload) fail(path, "packet of type " + type + " has no payload");
  if (type == SACCADE_TYPE_IMAGE)
    return write_image(*static_cast<const saccade_image_t*>(packet.payload), path);
  if (type == SACCADE_TYPE_AUDIO)
    return write_audio(*static_cast<const saccade_audio_t*>(packet.payload), path);
  if (type == SACCADE_TYPE_POINTS)
    return write_points(*static_cast<const saccade_points_t*>(packet.payload), path,
                        options.pcd_ascii);
  if (type == SACCADE_TYPE_OBJECTS) return write_objects(packet, path);
  if (type == SACCADE_TYPE_VECTOR) return write_vector(packet, path);
  if (type == SACCADE_TYPE_TEXT) return write_text(packet, path);
  write_blob(*static_cast<const saccade_blob_t*>(packet.payload), path);
}

}  // namespace saccade::host
