// Tests of the file codecs: images against OpenCV's own imread/imwrite, WAV against a file
// written byte by byte, PCD against hand-written ASCII and binary files, JSON round trips, and
// the error messages for bad files.
#include <saccade/host/io.hpp>

#include <doctest/doctest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

using namespace saccade::host;
namespace fs = std::filesystem;

namespace {

// A fresh directory removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("saccade_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path operator/(const std::string& name) const { return path / name; }
};

saccade_port_desc_t port(const char* name, const char* type, const std::vector<int32_t>& formats) {
  saccade_port_desc_t p{};
  p.struct_size = sizeof p;
  p.name = name;
  p.direction = SACCADE_PORT_INPUT;
  p.type = type;
  p.formats = formats.empty() ? nullptr : formats.data();
  p.format_count = static_cast<uint32_t>(formats.size());
  return p;
}

int cv_type_of(int32_t format) {
  switch (format) {
    case SACCADE_PIXEL_GRAY8: return CV_8UC1;
    case SACCADE_PIXEL_GRAY16: case SACCADE_PIXEL_DEPTH16: return CV_16UC1;
    case SACCADE_PIXEL_GRAY32F: case SACCADE_PIXEL_DEPTH32F: return CV_32FC1;
    default: return CV_8UC3;
  }
}

cv::Mat view(const PacketRef& p) {
  const saccade_image_t& i = *p.image();
  return cv::Mat(int(i.height), int(i.width), cv_type_of(i.format), i.data, i.stride);
}

// Exact equality, NaN equal to NaN.
bool same(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  if (a.depth() == CV_32F) {
    for (int y = 0; y < a.rows; ++y)
      for (int x = 0; x < a.cols; ++x) {
        const float u = a.at<float>(y, x), v = b.at<float>(y, x);
        if (!(u == v || (std::isnan(u) && std::isnan(v)))) return false;
      }
    return true;
  }
  return cv::norm(a, b, cv::NORM_INF) == 0;
}

cv::Mat random_mat(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  if (CV_MAT_DEPTH(type) == CV_32F)
    rng.fill(m, cv::RNG::UNIFORM, -1000.0, 1000.0);
  else if (CV_MAT_DEPTH(type) == CV_16U)
    rng.fill(m, cv::RNG::UNIFORM, 0, 65536);
  else
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

// A packet holding `m` in a padded buffer, to check that strides are honoured.
PacketRef packet_from(PacketFactory& f, const cv::Mat& m, int32_t format) {
  PacketRef p = f.image(99, uint32_t(m.cols), uint32_t(m.rows), format, 64);
  REQUIRE(p.image()->stride > uint32_t(m.cols) * bytes_per_pixel(format));
  cv::Mat dst = view(p);
  m.copyTo(dst);
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no error)";
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

template <typename T>
void append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

}  // namespace

TEST_CASE("8-bit images OpenCV writes are read pixel-exactly, in the port's format") {
  TempDir dir;
  PacketFactory f;
  const cv::Mat color = random_mat(7, 13, CV_8UC3, 1);
  const cv::Mat gray = random_mat(5, 11, CV_8UC1, 2);
  for (const char* ext : {"png", "bmp", "ppm"}) {
    const fs::path path = dir / (std::string("c.") + ext);
    REQUIRE(cv::imwrite(path.string(), color));
    PacketRef any = read_packet(f, 0, port("image", SACCADE_TYPE_IMAGE, {}), path);
    CHECK(any.image()->format == SACCADE_PIXEL_BGR8);
    CHECK(same(view(any), color));
    PacketRef rgb = read_packet(f, 0, port("image", SACCADE_TYPE_IMAGE, {SACCADE_PIXEL_RGB8}), path);
    cv::Mat expected_rgb;
    cv::cvtColor(color, expected_rgb, cv::COLOR_BGR2RGB);
    CHECK(rgb.image()->format == SACCADE_PIXEL_RGB8);
    CHECK(same(view(rgb), expected_rgb));
    // A gray-only port gets OpenCV's own BGR -> gray conversion.
    PacketRef g = read_packet(f, 0, port("image", SACCADE_TYPE_IMAGE, {SACCADE_PIXEL_GRAY8}), path);
    cv::Mat expected_gray;
    cv::cvtColor(color, expected_gray, cv::COLOR_BGR2GRAY);
    CHECK(g.image()->format == SACCADE_PIXEL_GRAY8);
    CHECK(same(view(g), expected_gray));
  }
  for (const char* ext : {"png", "pgm", "bmp"}) {
    const fs::path path = dir / (std::string("g.") + ext);
    REQUIRE(cv::imwrite(path.string(), gray));
    PacketRef p = read_packet(f, 0, port("image", SACCADE_TYPE_IMAGE, {}), path);
    CHECK(p.image()->format == SACCADE_PIXEL_GRAY8);
    CHECK(same(view(p), gray));
    // A color-only port gets the gray replicated.
    PacketRef c = read_packet(f, 0, port("image", SACCADE_TYPE_IMAGE, {SACCADE_PIXEL_BGR8}), path);
    cv::Mat expected;
    cv::cvtColor(gray, expected, cv::COLOR_GRAY2BGR);
    CHECK(same(view(c), expected));
  }
}

TEST_CASE("an alpha channel is dropped") {
  TempDir dir;
  PacketFactory f;
  const cv::Mat bgra = random_mat(4, 6, CV_8UC4, 3);
  REQUIRE(cv::imwrite((dir / "a.png").string(), bgra));
  PacketRef p = read_packet(f, 0, port("image", SACCADE_TYPE_IMAGE, {}), dir / "a.png");
  cv::Mat expected;
  cv::cvtColor(bgra, expected, cv::COLOR_BGRA2BGR);
  CHECK(p.image()->format == SACCADE_PIXEL_BGR8);
  CHECK(same(view(p), expected));
}

TEST_CASE("written images, from padded packets, are what OpenCV reads back") {
  TempDir dir;
  PacketFactory f;
  struct Case { int32_t format; int type; const char* ext; };
  for (const Case& c : {Case{SACCADE_PIXEL_GRAY8, CV_8UC1, "png"}, Case{SACCADE_PIXEL_BGR8, CV_8UC3, "png"},
                        Case{SACCADE_PIXEL_GRAY8, CV_8UC1, "pgm"}, Case{SACCADE_PIXEL_BGR8, CV_8UC3, "ppm"},
                        Case{SACCADE_PIXEL_BGR8, CV_8UC3, "bmp"}, Case{SACCADE_PIXEL_GRAY16, CV_16UC1, "png"},
                        Case{SACCADE_PIXEL_DEPTH16, CV_16UC1, "tiff"}, Case{SACCADE_PIXEL_GRAY32F, CV_32FC1, "tiff"},
                        Case{SACCADE_PIXEL_DEPTH32F, CV_32FC1, "tif"}}) {
    CAPTURE(pixel_format_name(c.format));
    CAPTURE(c.ext);
    const cv::Mat m = random_mat(9, 7, c.type, unsigned(c.format) * 7 + 1);
    const fs::path path = dir / (std::string("w_") + pixel_format_name(c.format) + "." + c.ext);
    write_packet(*packet_from(f, m, c.format).get(), path);
    const cv::Mat back = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
    CHECK(same(back, m));
  }
  // RGB8 packets are stored as the color they are, not with channels swapped.
  const cv::Mat rgb = random_mat(3, 5, CV_8UC3, 11);
  write_packet(*packet_from(f, rgb, SACCADE_PIXEL_RGB8).get(), dir / "rgb.png");
  cv::Mat back_bgr = cv::imread((dir / "rgb.png").string(), cv::IMREAD_UNCHANGED), back_rgb;
  cv::cvtColor(back_bgr, back_rgb, cv::COLOR_BGR2RGB);
  CHECK(same(back_rgb, rgb));
}

TEST_CASE("16-bit PNGs become DEPTH16 unless the port only takes GRAY16") {
  TempDir dir;
  PacketFactory f;
  const cv::Mat depth = random_mat(6, 5, CV_16UC1, 4);
  REQUIRE(cv::imwrite((dir / "d.png").string(), depth));
  PacketRef a = read_packet(f, 0, port("depth", SACCADE_TYPE_IMAGE, {}), dir / "d.png");
  CHECK(a.image()->format == SACCADE_PIXEL_DEPTH16);
  CHECK(same(view(a), depth));
  PacketRef b = read_packet(f, 0, port("depth", SACCADE_TYPE_IMAGE, {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16}),
                            dir / "d.png");
  CHECK(b.image()->format == SACCADE_PIXEL_GRAY16);
  CHECK(same(view(b), depth));
}

TEST_CASE("float maps round-trip exactly through TIFF and EXR, NaN included") {
  TempDir dir;
  PacketFactory f;
  cv::Mat m = random_mat(8, 9, CV_32FC1, 5);
  m.at<float>(2, 3) = std::numeric_limits<float>::quiet_NaN();
  m.at<float>(0, 0) = 1e-30f;
  for (const char* name : {"m.tiff", "m.exr"}) {
    CAPTURE(name);
    write_packet(*packet_from(f, m, SACCADE_PIXEL_DEPTH32F).get(), dir / name);
    PacketRef p = read_packet(f, 0, port("map", SACCADE_TYPE_IMAGE, {SACCADE_PIXEL_DEPTH32F}), dir / name);
    CHECK(p.image()->format == SACCADE_PIXEL_DEPTH32F);
    CHECK(same(view(p), m));
    PacketRef g = read_packet(f, 0, port("map", SACCADE_TYPE_IMAGE, {}), dir / name);
    CHECK(g.image()->format == SACCADE_PIXEL_GRAY32F);
  }
}

TEST_CASE("image errors name the file and what was expected") {
  TempDir dir;
  PacketFactory f;
  const auto any = port("image", SACCADE_TYPE_IMAGE, {});
  write_bytes(dir / "foo.png", "this is not a PNG");
  CHECK(error_of([&] { read_packet(f, 0, any, dir / "foo.png"); }) ==
        (dir / "foo.png").string() + ": not an image OpenCV can read");
  CHECK(error_of([&] { read_packet(f, 0, any, dir / "missing.png"); }) ==
        (dir / "missing.png").string() + ": no such file");
  CHECK(error_of([&] { read_packet(f, 0, any, dir / "x.wav"); }).find(
            "x.wav: port 'image' takes saccade.image; expected a file ending in png") !=
        std::string::npos);

  REQUIRE(cv::imwrite((dir / "g.png").string(), random_mat(3, 3, CV_8UC1, 6)));
  const std::string e = error_of(
      [&] { read_packet(f, 0, port("map", SACCADE_TYPE_IMAGE, {SACCADE_PIXEL_GRAY32F}), dir / "g.png"); });
  CHECK(e == (dir / "g.png").string() +
                 ": port 'map' accepts GRAY32F; the file is 8-bit gray (could be GRAY8, BGR8, "
                 "RGB8), and bit depths are not converted implicitly");

  REQUIRE(cv::imwrite((dir / "c16.png").string(), random_mat(3, 3, CV_16UC3, 7)));
  CHECK(error_of([&] { read_packet(f, 0, any, dir / "c16.png"); }).find("16-bit color images are not supported") !=
        std::string::npos);

  PacketRef map = packet_from(f, random_mat(3, 3, CV_32FC1, 8), SACCADE_PIXEL_GRAY32F);
  const std::string w = error_of([&] { write_packet(*map.get(), dir / "map.png"); });
  CHECK(w.find("map.png: GRAY32F images hold float values that .png cannot store without rescaling; "
               "write .tiff or .exr") != std::string::npos);
  CHECK(!fs::exists(dir / "map.png"));
  PacketRef d16 = packet_from(f, random_mat(3, 3, CV_16UC1, 9), SACCADE_PIXEL_DEPTH16);
  CHECK(error_of([&] { write_packet(*d16.get(), dir / "d.jpg"); }).find("DEPTH16 images are 16-bit; .jpg cannot") !=
        std::string::npos);
  CHECK(error_of([&] { write_packet(*d16.get(), dir / "nodir" / "d.png"); }).find("does not exist") !=
        std::string::npos);
}

TEST_CASE("JPEG keeps size and is close to the original") {
  TempDir dir;
  PacketFactory f;
  cv::Mat smooth(32, 48, CV_8UC3);
  for (int y = 0; y < smooth.rows; ++y)
    for (int x = 0; x < smooth.cols; ++x) smooth.at<cv::Vec3b>(y, x) = cv::Vec3b(uchar(x * 5), uchar(y * 7), 128);
  write_packet(*packet_from(f, smooth, SACCADE_PIXEL_BGR8).get(), dir / "s.jpg");
  PacketRef p = read_packet(f, 0, port("image", SACCADE_TYPE_IMAGE, {}), dir / "s.jpg");
  CHECK(p.image()->width == 48);
  CHECK(p.image()->height == 32);
  CHECK(cv::norm(view(p), smooth, cv::NORM_L1) / double(smooth.total() * 3) < 3.0);
}

TEST_CASE("a 16-bit PCM WAV written byte by byte is read as normalized floats") {
  TempDir dir;
  PacketFactory f;
  const std::vector<int16_t> samples = {0, 16384, -16384, 32767, -32768, 8192, 1, -1};  // 4 frames x 2
  std::string wav = "RIFF";
  append<uint32_t>(wav, 36 + uint32_t(samples.size() * 2));
  wav += "WAVEfmt ";
  append<uint32_t>(wav, 16);
  append<uint16_t>(wav, 1);  // PCM
  append<uint16_t>(wav, 2);  // channels
  append<uint32_t>(wav, 16000);
  append<uint32_t>(wav, 16000 * 4);
  append<uint16_t>(wav, 4);
  append<uint16_t>(wav, 16);
  wav += "data";
  append<uint32_t>(wav, uint32_t(samples.size() * 2));
  for (int16_t s : samples) append(wav, s);
  write_bytes(dir / "pcm.wav", wav);

  PacketRef p = read_packet(f, 0, port("audio", SACCADE_TYPE_AUDIO, {}), dir / "pcm.wav");
  const saccade_audio_t& a = *p.audio();
  CHECK(a.sample_rate == 16000);
  CHECK(a.channels == 2);
  CHECK(a.frames == 4);
  for (size_t i = 0; i < samples.size(); ++i) CHECK(a.data[i] == doctest::Approx(samples[i] / 32768.0).epsilon(1e-9));
}

TEST_CASE("float WAV round-trips sample values exactly") {
  TempDir dir;
  PacketFactory f;
  PacketRef p = f.audio(1, 48000, 3, 5);
  for (uint32_t i = 0; i < 15; ++i) p.audio()->data[i] = std::sin(float(i)) * 0.9f;
  p.audio()->data[4] = 1.5f;  // out of [-1, 1]: float WAV keeps it
  write_packet(*p.get(), dir / "f.wav");
  PacketRef q = read_packet(f, 2, port("audio", SACCADE_TYPE_AUDIO, {}), dir / "f.wav");
  REQUIRE(q.audio()->channels == 3);
  CHECK(q.audio()->sample_rate == 48000);
  REQUIRE(q.audio()->frames == 5);
  CHECK(std::memcmp(q.audio()->data, p.audio()->data, 15 * sizeof(float)) == 0);
  // Float32 WAV header: format tag 3 (IEEE float), 32 bits per sample.
  std::ifstream in(dir / "f.wav", std::ios::binary);
  std::string header(44, '\0');
  in.read(header.data(), 44);
  uint16_t tag, bits;
  std::memcpy(&tag, header.data() + 20, 2);
  std::memcpy(&bits, header.data() + 34, 2);
  CHECK((tag == 3 || tag == 0xFFFE));
  CHECK(bits == 32);
}

TEST_CASE("audio errors") {
  TempDir dir;
  PacketFactory f;
  write_bytes(dir / "x.wav", "not a wav at all, just text");
  CHECK(error_of([&] { read_packet(f, 0, port("audio", SACCADE_TYPE_AUDIO, {}), dir / "x.wav"); })
            .rfind((dir / "x.wav").string() + ": not a sound file libsndfile can read", 0) == 0);
  PacketRef p = f.audio(1, 8000, 1, 4);
  CHECK(error_of([&] { write_packet(*p.get(), dir / "x.flac"); }).find("expected a file ending in wav") !=
        std::string::npos);
}

TEST_CASE("an ASCII PCD with every field, organized, is read as written") {
  TempDir dir;
  PacketFactory f;
  // rgb as PCL writes it in ASCII (packed uint32) and as older writers did (the float with those bits).
  float old_style;
  const uint32_t packed = 0x00102030;  // r 0x10, g 0x20, b 0x30
  std::memcpy(&old_style, &packed, 4);
  char old_text[64];
  std::snprintf(old_text, sizeof old_text, "%.9g", double(old_style));
  write_bytes(dir / "a.pcd",
              "# .PCD v0.7 - Point Cloud Data file format\n"
              "VERSION 0.7\n"
              "FIELDS x y z intensity rgb ring normal\n"
              "SIZE 4 4 4 4 4 2 4\n"
              "TYPE F F F F F U F\n"
              "COUNT 1 1 1 1 1 1 3\n"
              "WIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n"
              "1 2 3 0.5 16711680 7 0 0 1\n"
              "-1.5 0 nan 1 65280 0 0 0 1\n"
              "\n"
              "0.25 0.125 4 2 255 65535 0 0 1\n"
              "10 20 30 3 " + std::string(old_text) + " 3 0 0 1\n");
  PacketRef p = read_packet(f, 0, port("cloud", SACCADE_TYPE_POINTS, {}), dir / "a.pcd");
  const saccade_points_t& c = *p.points();
  CHECK(c.width == 2);
  CHECK(c.height == 2);
  CHECK(c.count == 4);
  CHECK(c.fields == (SACCADE_POINT_INTENSITY | SACCADE_POINT_RGB | SACCADE_POINT_RING));
  auto xyz = [&](uint32_t i, int k) { float v; std::memcpy(&v, c.data + i * c.point_stride + 4 * k, 4); return v; };
  auto inten = [&](uint32_t i) { float v; std::memcpy(&v, c.data + i * c.point_stride + c.offset_intensity, 4); return v; };
  auto rgb = [&](uint32_t i, int k) { return c.data[i * c.point_stride + c.offset_rgb + k]; };
  auto ring = [&](uint32_t i) { uint16_t v; std::memcpy(&v, c.data + i * c.point_stride + c.offset_ring, 2); return v; };
  CHECK(xyz(0, 0) == 1.0f);
  CHECK(xyz(0, 2) == 3.0f);
  CHECK(xyz(1, 0) == -1.5f);
  CHECK(std::isnan(xyz(1, 2)));
  CHECK(xyz(2, 1) == 0.125f);
  CHECK(inten(0) == 0.5f);
  CHECK(inten(3) == 3.0f);
  CHECK(rgb(0, 0) == 255);  // 16711680 = 0xFF0000: red
  CHECK(rgb(0, 1) == 0);
  CHECK(rgb(1, 1) == 255);  // green
  CHECK(rgb(2, 2) == 255);  // blue
  CHECK(rgb(2, 3) == 255);  // rgb (not rgba): opaque
  CHECK(rgb(3, 0) == 0x10);
  CHECK(rgb(3, 1) == 0x20);
  CHECK(rgb(3, 2) == 0x30);
  CHECK(ring(0) == 7);
  CHECK(ring(2) == 65535);
}

TEST_CASE("a binary PCD with other fields and types is read; only x y z kept when alone") {
  TempDir dir;
  PacketFactory f;
  std::string pcd =
      "VERSION .7\nFIELDS x y z _ intensity ring\nSIZE 8 4 4 1 2 1\nTYPE F F F U U U\n"
      "COUNT 1 1 1 3 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary\n";
  for (int i = 0; i < 3; ++i) {
    append<double>(pcd, 0.5 + i);
    append<float>(pcd, -float(i));
    append<float>(pcd, 100.0f * float(i));
    pcd += "pad";
    append<uint16_t>(pcd, uint16_t(1000 + i));
    append<uint8_t>(pcd, uint8_t(i * 2));
  }
  write_bytes(dir / "b.pcd", pcd);
  PacketRef p = read_packet(f, 0, port("cloud", SACCADE_TYPE_POINTS, {}), dir / "b.pcd");
  const saccade_points_t& c = *p.points();
  REQUIRE(c.count == 3);
  CHECK(c.fields == (SACCADE_POINT_INTENSITY | SACCADE_POINT_RING));
  for (uint32_t i = 0; i < 3; ++i) {
    float v[3], inten;
    uint16_t ring;
    std::memcpy(v, c.data + i * c.point_stride, 12);
    std::memcpy(&inten, c.data + i * c.point_stride + c.offset_intensity, 4);
    std::memcpy(&ring, c.data + i * c.point_stride + c.offset_ring, 2);
    CHECK(v[0] == 0.5f + float(i));
    CHECK(v[1] == -float(i));
    CHECK(v[2] == 100.0f * float(i));
    CHECK(inten == float(1000 + i));
    CHECK(ring == i * 2);
  }
}

TEST_CASE("PCD written binary and ASCII reads back bit-exactly") {
  TempDir dir;
  PacketFactory f;
  PacketRef p = f.points(1, 3, 2, SACCADE_POINT_INTENSITY | SACCADE_POINT_RGB | SACCADE_POINT_RING);
  saccade_points_t& c = *p.points();
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-50.f, 50.f);
  for (uint32_t i = 0; i < c.count; ++i) {
    uint8_t* pt = c.data + i * c.point_stride;
    float xyz[3] = {u(rng), u(rng), i == 4 ? std::numeric_limits<float>::quiet_NaN() : u(rng)};
    std::memcpy(pt, xyz, 12);
    const float inten = u(rng);
    std::memcpy(pt + c.offset_intensity, &inten, 4);
    const uint8_t color[4] = {uint8_t(rng()), uint8_t(rng()), uint8_t(rng()), 255};
    std::memcpy(pt + c.offset_rgb, color, 4);
    const uint16_t ring = uint16_t(rng());
    std::memcpy(pt + c.offset_ring, &ring, 2);
  }
  for (bool ascii : {false, true}) {
    CAPTURE(ascii);
    const fs::path path = dir / (ascii ? "a.pcd" : "b.pcd");
    write_packet(*p.get(), path, WriteOptions{ascii});
    std::ifstream in(path);
    std::string header((std::istreambuf_iterator<char>(in)), {});
    CHECK(header.find(ascii ? "DATA ascii\n" : "DATA binary\n") != std::string::npos);
    CHECK(header.find("WIDTH 3\nHEIGHT 2\n") != std::string::npos);
    PacketRef q = read_packet(f, 2, port("cloud", SACCADE_TYPE_POINTS, {}), path);
    const saccade_points_t& d = *q.points();
    REQUIRE(d.count == c.count);
    CHECK(d.width == 3);
    CHECK(d.height == 2);
    CHECK(d.fields == c.fields);
    REQUIRE(d.point_stride == c.point_stride);
    for (uint32_t i = 0; i < c.count; ++i) {
      CAPTURE(i);
      const uint8_t* a = c.data + i * c.point_stride;
      const uint8_t* b = d.data + i * d.point_stride;
      // NaN compares by bit pattern class: both NaN.
      for (int k = 0; k < 3; ++k) {
        float x, y;
        std::memcpy(&x, a + 4 * k, 4);
        std::memcpy(&y, b + 4 * k, 4);
        CHECK((x == y || (std::isnan(x) && std::isnan(y))));
      }
      CHECK(std::memcmp(a + c.offset_intensity, b + d.offset_intensity, 4) == 0);
      CHECK(std::memcmp(a + c.offset_rgb, b + d.offset_rgb, 4) == 0);
      CHECK(std::memcmp(a + c.offset_ring, b + d.offset_ring, 2) == 0);
    }
  }
}

TEST_CASE("bad PCD files are reported with file and line") {
  TempDir dir;
  PacketFactory f;
  const auto cloud = port("cloud", SACCADE_TYPE_POINTS, {});
  auto error_for = [&](const std::string& content) {
    write_bytes(dir / "cloud.pcd", content);
    return error_of([&] { read_packet(f, 0, cloud, dir / "cloud.pcd"); });
  };
  const std::string at = (dir / "cloud.pcd").string();
  CHECK(error_for("# c\nVERSION 0.7\n\n# c\nFIELDS x y intensity\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\n"
                  "DATA ascii\n1 2 3\n") == at + ":5: FIELDS line missing z");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n") ==
        at + ":2: SIZE has 2 entries; FIELDS has 3");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA ascii\n1 2 3\n4 5\n") ==
        at + ":7: expected 3 values, found 2");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA ascii\n1 2 3\n") ==
        at + ": expected 2 points, found 1");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 two 3\n") ==
        at + ":6: field 'y' value 'two' is not a number");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA binary\n0123456789ab") ==
        at + ": binary data truncated: expected 24 bytes after the header, found 12");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nDATA binary_compressed\n") ==
        at + ":5: DATA binary_compressed is not supported; save the cloud as binary or ascii");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n") ==
        at + ": POINTS 3 is not WIDTH x HEIGHT = 2 x 2");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000\nHEIGHT 100000\nDATA ascii\n1 2 3\n") ==
        at + ": WIDTH x HEIGHT = 100000 x 100000 is more points than a cloud can hold (4294967295)");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 60000\nHEIGHT 60000\nDATA ascii\n1 2 3\n") ==
        at + ": ascii data too short for 3600000000 points (6 bytes)");
  CHECK(error_for("FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n") ==
        at + ":2: field 'z' has SIZE 3, which TYPE F does not allow");
  CHECK(error_for("ply\nformat ascii 1.0\n").rfind(at + ":1: unknown header line 'ply'; not a PCD file?", 0) == 0);
}

TEST_CASE("objects JSON round-trips and follows the documented schema") {
  TempDir dir;
  PacketFactory f;
  write_bytes(dir / "o.json", R"({"frame_id": "camera", "timestamp_ns": 123456789,
    "objects": [{"id": 3, "label": "person", "score": 0.75, "box": [10, 20, 30.5, 40],
                 "position": [1, -2, 0.5], "attributes": {"attention": 0.25, "distance": 2}},
                {"label": "cup"}]})");
  PacketRef p = read_packet(f, 0, port("objects", SACCADE_TYPE_OBJECTS, {}), dir / "o.json");
  CHECK(p->timestamp_ns == 123456789);
  CHECK(std::string(p->frame_id) == "camera");
  const saccade_objects_t& o = *p.objects();
  REQUIRE(o.count == 2);
  CHECK(o.items[0].id == 3);
  CHECK(std::string(o.items[0].label) == "person");
  CHECK(o.items[0].score == 0.75f);
  CHECK(o.items[0].flags == (SACCADE_OBJECT_HAS_BOX | SACCADE_OBJECT_HAS_POSITION));
  CHECK(o.items[0].box[2] == 30.5f);
  CHECK(o.items[0].position[1] == -2.0f);
  REQUIRE(o.items[0].attribute_count == 2);
  CHECK(std::string(o.items[0].attributes[0].name) == "attention");
  CHECK(o.items[0].attributes[0].value == 0.25f);
  CHECK(o.items[1].id == -1);
  CHECK(o.items[1].flags == 0);
  CHECK(o.items[1].attribute_count == 0);

  write_packet(*p.get(), dir / "o2.json");
  PacketRef q = read_packet(f, 1, port("objects", SACCADE_TYPE_OBJECTS, {}), dir / "o2.json");
  REQUIRE(q.objects()->count == 2);
  CHECK(std::memcmp(q.objects()->items, o.items, 2 * sizeof(saccade_object_t)) == 0);
  CHECK(q->timestamp_ns == 123456789);

  write_bytes(dir / "bare.json", R"([{"id": 1}])");
  CHECK(read_packet(f, 0, port("objects", SACCADE_TYPE_OBJECTS, {}), dir / "bare.json").objects()->count == 1);
}

TEST_CASE("vector and text files") {
  TempDir dir;
  PacketFactory f;
  write_bytes(dir / "v.json", R"({"values": [0.5, -1, null], "names": ["pan", "tilt", "zoom"]})");
  PacketRef v = read_packet(f, 0, port("v", SACCADE_TYPE_VECTOR, {}), dir / "v.json");
  REQUIRE(v.vector()->count == 3);
  CHECK(v.vector()->data[0] == 0.5f);
  CHECK(std::isnan(v.vector()->data[2]));
  CHECK(std::string(v.vector()->names + SACCADE_NAME_SIZE) == "tilt");
  write_packet(*v.get(), dir / "v2.json");
  PacketRef w = read_packet(f, 1, port("v", SACCADE_TYPE_VECTOR, {}), dir / "v2.json");
  REQUIRE(w.vector()->count == 3);
  CHECK(w.vector()->data[1] == -1.0f);
  CHECK(std::isnan(w.vector()->data[2]));
  CHECK(std::memcmp(w.vector()->names, v.vector()->names, 3 * SACCADE_NAME_SIZE) == 0);
  write_bytes(dir / "bare.json", "[1, 2.5]");
  PacketRef b = read_packet(f, 0, port("v", SACCADE_TYPE_VECTOR, {}), dir / "bare.json");
  CHECK(b.vector()->count == 2);
  CHECK(b.vector()->names == nullptr);

  write_bytes(dir / "t.txt", "this is the kitchen\n");
  PacketRef t = read_packet(f, 0, port("t", SACCADE_TYPE_TEXT, {}), dir / "t.txt");
  CHECK(std::string(t.text()->data) == "this is the kitchen");
  CHECK(t.text()->length == 19);
  write_packet(*t.get(), dir / "t.json");
  PacketRef u = read_packet(f, 0, port("t", SACCADE_TYPE_TEXT, {}), dir / "t.json");
  CHECK(std::string(u.text()->data) == "this is the kitchen");
  write_packet(*u.get(), dir / "t2.txt");
  std::ifstream in(dir / "t2.txt");
  CHECK(std::string((std::istreambuf_iterator<char>(in)), {}) == "this is the kitchen\n");
  PacketRef bad = f.text(3, std::string("caf\xe9"));  // Latin-1, not UTF-8
  CHECK(error_of([&] { write_packet(*bad.get(), dir / "bad.json"); }) ==
        (dir / "bad.json").string() + ": a string is not valid UTF-8; JSON cannot hold it");
  CHECK(!fs::exists(dir / "bad.json"));
  write_bytes(dir / "s.json", R"("café")");
  CHECK(std::string(read_packet(f, 0, port("t", SACCADE_TYPE_TEXT, {}), dir / "s.json").text()->data) == "café");
}

TEST_CASE("JSON errors name the file and the place") {
  TempDir dir;
  PacketFactory f;
  auto error_for = [&](const char* type, const std::string& content) {
    write_bytes(dir / "bad.json", content);
    return error_of([&] { read_packet(f, 0, port("in", type, {}), dir / "bad.json"); });
  };
  const std::string at = (dir / "bad.json").string() + ": ";
  CHECK(error_for(SACCADE_TYPE_OBJECTS, "{\"objects\": [}").rfind(at + "not valid JSON: parse error at line 1, column 14", 0) == 0);
  CHECK(error_for(SACCADE_TYPE_OBJECTS, R"({"objects": [{"lable": "x"}]})") ==
        at + "objects[0]: unknown key 'lable' (expected id, label, score, box, position, attributes)");
  CHECK(error_for(SACCADE_TYPE_OBJECTS, R"({"objects": [{}, {"box": [1, 2, 3]}]})") ==
        at + "objects[1].box: must be an array of 4 numbers");
  CHECK(error_for(SACCADE_TYPE_OBJECTS, R"([{"label": "a label that is far too long for the field"}])") ==
        at + "objects[0].label: 'a label that is far too long for the field' is longer than 31 bytes");
  CHECK(error_for(SACCADE_TYPE_VECTOR, R"({"values": [1, "two"]})") == at + "values[1]: must be a number, not \"two\"");
  CHECK(error_for(SACCADE_TYPE_VECTOR, R"({"values": [1, 2], "names": ["a"]})") ==
        at + "names: must be an array of 2 strings, one per value");
  CHECK(error_for(SACCADE_TYPE_TEXT, "42") == at + "expected {\"text\": \"...\"} or a JSON string");
}

TEST_CASE("third-party types are carried as raw bytes") {
  TempDir dir;
  PacketFactory f;
  const std::string bytes("\x00\x01\x02zz\xff", 6);
  write_bytes(dir / "raw.bin", bytes);
  PacketRef p = read_packet(f, 0, port("raw", "org.example.raw", {}), dir / "raw.bin");
  CHECK(std::string(p->type) == "org.example.raw");
  REQUIRE(p.blob()->size == 6);
  CHECK(std::memcmp(p.blob()->data, bytes.data(), 6) == 0);
  write_packet(*p.get(), dir / "raw2.bin");
  std::ifstream in(dir / "raw2.bin", std::ios::binary);
  CHECK(std::string((std::istreambuf_iterator<char>(in)), {}) == bytes);
}
