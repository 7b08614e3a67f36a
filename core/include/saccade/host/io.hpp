// File codecs of the host: read a file into a packet for a given input port, write a packet to a
// file. The format is chosen by the file's extension; see file_formats() and docs/cli.md.
//
//   saccade.image    .png .jpg .jpeg .bmp .ppm .pgm .pnm (8-bit; 16-bit in PNG/PGM/TIFF),
//                    .tif .tiff .exr (32-bit float maps)
//   saccade.audio    .wav .flac .ogg ... (anything libsndfile reads); written as float32 WAV
//   saccade.points   .pcd (ASCII and binary; fields x y z [intensity] [rgb|rgba] [ring])
//   saccade.objects  .json
//   saccade.vector   .json
//   saccade.text     .txt .json
//   other type ids   any file, carried as raw bytes in a blob
//
// Every failure throws FileError whose what() starts with the path, e.g.
// "foo.png: not an image OpenCV can read" or "cloud.pcd:5: FIELDS line missing x".
#pragma once

#include <saccade/host/runtime.hpp>
#include <saccade/saccade.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::host {

class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One row of the file formats table (for --help and docs).
struct FileFormat {
  const char* type;        // port type id
  const char* extensions;  // "png jpg jpeg bmp ppm pgm pnm"
  const char* notes;       // how packet formats map to files
};
const std::vector<FileFormat>& file_formats();

// Whether a file with this extension can be read for a port of this type (extension only; the
// content is checked when reading).
bool can_read(const std::string& type, const std::filesystem::path& path);
bool can_write(const std::string& type, const std::filesystem::path& path);

struct WriteOptions {
  bool pcd_ascii = false;  // PCD: DATA ascii instead of binary
};

// Reads `path` into a packet suitable for input port `port` (its type, and for images its
// accepted pixel formats), allocated from `packets` in pool `pool`. Throws FileError.
PacketRef read_packet(PacketFactory& packets, uint64_t pool, const saccade_port_desc_t& port,
                      const std::filesystem::path& path);

// Writes a packet to `path`, format by extension. Throws FileError (unknown extension for the
// packet's type, a pixel format the file format cannot hold, I/O failure).
void write_packet(const saccade_packet_t& packet, const std::filesystem::path& path,
                  const WriteOptions& options = {});

// Typed readers, used by read_packet. `port_name` only appears in messages.
// Images: the pixel format is chosen among `accepted` (empty = any):
//   8-bit gray file   -> GRAY8, else BGR8, else RGB8 (gray replicated)
//   8-bit color file  -> BGR8, else RGB8, else GRAY8 (converted with cv::COLOR_BGR2GRAY);
//                        an alpha channel is dropped
//   16-bit gray file  -> DEPTH16, else GRAY16 (same values)
//   32-bit float file -> GRAY32F, else DEPTH32F (same values)
// Anything else (8-bit file for a float-only port, 16-bit color, ...) is refused with a message
// naming the file's kind and the port's formats: bit depths are never rescaled implicitly.
PacketRef read_image(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path,
                     std::span<const int32_t> accepted, const std::string& port_name);
PacketRef read_audio(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path);
PacketRef read_points(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path);
PacketRef read_objects(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path);
PacketRef read_vector(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path);
PacketRef read_text(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path);

// Typed writers, used by write_packet.
// Images: GRAY8/RGB8/BGR8 to any image extension; GRAY16/DEPTH16 to .png .pgm .ppm .pnm .tif
// .tiff; GRAY32F/DEPTH32F to .tif .tiff .exr only (a float map written to PNG is refused with
// a message suggesting .tiff; nothing is rescaled implicitly).
void write_image(const saccade_image_t& image, const std::filesystem::path& path);
// Why an image of `format` cannot be written to `path` ("" when it can), e.g.
// "GRAY32F images hold float values that .png cannot store without rescaling; write .tiff or .exr instead".
std::string image_write_problem(int32_t format, const std::filesystem::path& path);
void write_audio(const saccade_audio_t& audio, const std::filesystem::path& path);
void write_points(const saccade_points_t& points, const std::filesystem::path& path,
                  bool ascii);
void write_objects(const saccade_packet_t& packet, const std::filesystem::path& path);
void write_vector(const saccade_packet_t& packet, const std::filesystem::path& path);
void write_text(const saccade_packet_t& packet, const std::filesystem::path& path);

}  // namespace saccade::host
