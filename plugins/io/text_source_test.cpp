// Tests of saccade.io.text_source through the plugin ABI: a timed file released by a clock at
// the frames whose time reaches each line, the same file as a source (one packet per time), the
// timestamp modes, the file:line errors, and lines written by two clients of the Unix socket.
#include <saccade/test/harness.hpp>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <opencv2/core.hpp>

using namespace saccade::test;

// Helpers and test cases in one named namespace: the io tests are built as unity batches.
namespace text_source_test {
const char* kTextSourceId = "saccade.io.text_source";

std::string text_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.text());
  return std::string(p.text()->data, p.text()->length);
}

// One clock call at `t_ns`: the status and the text ("" when nothing came out).
std::pair<saccade_status_t, std::string> tick(Harness& h, saccade::host::NodeInstance& node,
                                              int64_t t_ns) {
  PacketRef frame = h.image(cv::Mat(2, 2, CV_8UC1, cv::Scalar(0)), SACCADE_PIXEL_GRAY8, 1, t_ns);
  auto r = node.process({{frame}}, t_ns);
  if (r.outputs.empty() || !r.outputs[0]) return {r.status, ""};
  CHECK(r.outputs[0]->timestamp_ns == t_ns);
  return {r.status, text_of(r.outputs[0])};
}

const char* kTour =
    "# the teaching tour\n"
    "0.5 this is the living room\r\n"
    "\n"
    "  13   stop  \n"
    "16 this is the hallway\n"
    "16 no, wait\n"
    "untimed line\n"
    "25.25 retrain\n";

int connect_to(const fs::path& socket_path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::snprintf(address.sun_path, sizeof address.sun_path, "%s", socket_path.c_str());
  REQUIRE(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
  return fd;
}

void send_all(int fd, const std::string& bytes) {
  REQUIRE(::write(fd, bytes.data(), bytes.size()) == ssize_t(bytes.size()));
}

TEST_CASE("text_source: a clock releases each line at the first frame at or after its time") {
  const fs::path dir = scratch_dir("text_source_clock");
  write_text(dir / "tour.txt", kTour);
  Harness h;
  auto node = h.make(kTextSourceId, {{"path", (dir / "tour.txt").string()}});
  // Frames at 10 fps: 0.0 s has nothing, 0.5 s the first line (exactly due), 13 s "stop".
  const auto nothing = tick(h, *node, 0);
  CHECK(nothing.first == SACCADE_NO_OUTPUT);
  CHECK(nothing.second.empty());
  CHECK(tick(h, *node, 400'000'000).second.empty());
  CHECK(tick(h, *node, 500'000'000).second == "this is the living room");
  CHECK(tick(h, *node, 600'000'000).second.empty());
  CHECK(tick(h, *node, 13'000'000'000).second == "stop");
  // A frame late past several lines gets them all, in file order; the untimed line shares the
  // 16 s of the line before it.
  CHECK(tick(h, *node, 20'000'000'000).second == "this is the hallway\nno, wait\nuntimed line");
  CHECK(tick(h, *node, 25'200'000'000).second.empty());
  CHECK(tick(h, *node, 25'300'000'000).second == "retrain");
  CHECK(tick(h, *node, 99'000'000'000).second.empty());
}

TEST_CASE("text_source: unclocked, a file gives one packet per time, then the end") {
  const fs::path dir = scratch_dir("text_source_source");
  write_text(dir / "tour.txt", kTour);
  Harness h;
  auto node = h.make(kTextSourceId, {{"path", (dir / "tour.txt").string()}, {"frame_id", "mic"}});
  auto packets = h.drain(*node);
  REQUIRE(packets.size() == 4);
  CHECK(text_of(packets[0]) == "this is the living room");
  CHECK(packets[0]->timestamp_ns == 500'000'000);
  CHECK(std::string(packets[0]->frame_id) == "mic");
  CHECK(text_of(packets[1]) == "stop");
  CHECK(packets[1]->timestamp_ns == 13'000'000'000);
  CHECK(text_of(packets[2]) == "this is the hallway\nno, wait\nuntimed line");
  CHECK(packets[2]->timestamp_ns == 16'000'000'000);
  CHECK(packets[3]->timestamp_ns == 25'250'000'000);

  // timestamps: none keeps the numbers as text, all due at 0.
  auto plain =
      h.make(kTextSourceId, {{"path", (dir / "tour.txt").string()}, {"timestamps", "none"}});
  auto all = h.drain(*plain);
  REQUIRE(all.size() == 1);
  CHECK(text_of(all[0]) ==
        "0.5 this is the living room\n13   stop\n16 this is the hallway\n16 no, wait\n"
        "untimed line\n25.25 retrain");
  // A first word that only looks like a number is text: "1e" and "3rd" have no time.
  write_text(dir / "words.txt", "1e the kitchen\n3rd room\n2 x\n");
  auto words = h.drain(*h.make(kTextSourceId, {{"path", (dir / "words.txt").string()}}));
  REQUIRE(words.size() == 2);
  CHECK(text_of(words[0]) == "1e the kitchen\n3rd room");
  CHECK(words[0]->timestamp_ns == 0);
  CHECK(words[1]->timestamp_ns == 2'000'000'000);
}

TEST_CASE("text_source: bad lines and params are refused with file:line and the rule") {
  const fs::path dir = scratch_dir("text_source_errors");
  Harness h;
  const std::string file = (dir / "bad.txt").string();
  write_text(dir / "bad.txt", "1 a\n# note\n5 b\n4.5 c\n");
  CHECK(contains(h.create_error(kTextSourceId, {{"path", file}}),
                 "bad.txt:4: time 4.5 s is earlier than the previous line's 5"));
  write_text(dir / "bad.txt", "-2 a\n");
  CHECK(contains(h.create_error(kTextSourceId, {{"path", file}}),
                 "bad.txt:1: time '-2' is not a time in seconds from 0 to 9.2e9"));
  write_text(dir / "bad.txt", "1 a\nno time here\n");
  CHECK(contains(h.create_error(kTextSourceId, {{"path", file}, {"timestamps", "required"}}),
                 "bad.txt:2: no time: a line must start with its time in seconds"));
  write_text(dir / "bad.txt", "1 a\n7\n");
  CHECK(contains(h.create_error(kTextSourceId, {{"path", file}}),
                 "bad.txt:2: a time without text"));
  CHECK(contains(h.create_error(kTextSourceId, {{"path", (dir / "none.txt").string()}}),
                 "none.txt': no such file"));
  CHECK(contains(h.create_error(kTextSourceId, {}),
                 "param 'path': source 'file' needs a text file"));
  CHECK(contains(h.create_error(kTextSourceId, {{"source", "socket"}, {"path", file}}),
                 "bad.txt' exists and is not a socket"));
}

TEST_CASE("text_source: lines from two socket clients, partial lines joined, clocked") {
  const fs::path socket_path =
      fs::temp_directory_path() / ("saccade_text_" + std::to_string(::getpid()) + ".sock");
  Harness h;
  {
    auto node = h.make(kTextSourceId, {{"source", "socket"}, {"path", socket_path.string()}});
    REQUIRE(fs::exists(socket_path));
    CHECK(tick(h, *node, 0).first == SACCADE_NO_OUTPUT);
    const int a = connect_to(socket_path), b = connect_to(socket_path);
    send_all(a, "this is the ");  // the rest of the line comes later
    send_all(b, "stop\n");
    CHECK(tick(h, *node, 100).second == "stop");
    send_all(a, "kitchen\n");
    // A timed line waits for its time; a bad one is dropped with a warning naming the client.
    send_all(b, "30 retrain\n-1 x\n");
    CHECK(tick(h, *node, 200).second == "this is the kitchen");
    CHECK(tick(h, *node, 29'000'000'000).second.empty());
    CHECK(tick(h, *node, 30'000'000'000).second == "retrain");
    bool warned = false;
    for (const auto& line : h.logs) warned = warned || contains(line, "client 2 line 3: time '-1'");
    CHECK(warned);
    // A client that closes without a final newline still delivers its last line.
    send_all(a, "label pantry");
    ::close(a);
    ::close(b);
    CHECK(tick(h, *node, 31'000'000'000).second == "label pantry");
  }
  CHECK(!fs::exists(socket_path));  // removed with the node
}

}  // namespace text_source_test
