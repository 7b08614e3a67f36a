// Tests of saccade.io.jsonl_writer through the plugin ABI: the lines it writes are parsed back
// with nlohmann::json and compared field by field with the packets sent.
#include <saccade/test/harness.hpp>

#include <nlohmann/json.hpp>

#include <fstream>
#include <limits>

using namespace saccade::test;
using nlohmann::json;

namespace {
const char* kJsonlWriterId = "saccade.io.jsonl_writer";

std::vector<json> read_lines(const fs::path& file) {
  std::ifstream in(file);
  REQUIRE(in);
  std::vector<json> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(json::parse(line));
  return lines;
}

saccade_object_t& object_at(const saccade_objects_t& o, uint32_t k) {
  return *reinterpret_cast<saccade_object_t*>(reinterpret_cast<uint8_t*>(o.items) +
                                              size_t(k) * o.item_size);
}
}  // namespace

TEST_CASE("jsonl_writer: objects, vectors and text, one flushed line per packet") {
  const fs::path dir = scratch_dir("jsonl");
  const fs::path file = dir / "logs/run.jsonl";
  Harness h;
  auto node = h.make(kJsonlWriterId, {{"path", file.string()}});

  PacketRef objects = h.packets->objects(1, 4);
  objects->timestamp_ns = 1500;
  objects->seq = 7;
  std::snprintf(objects->frame_id, SACCADE_FRAME_ID_SIZE, "camera");
  saccade_objects_t& o = *objects.objects();
  o.count = 2;
  saccade_object_t& a = object_at(o, 0);
  a.id = 3;
  std::snprintf(a.label, SACCADE_NAME_SIZE, "cup");
  a.score = 0.75f;
  a.flags = SACCADE_OBJECT_HAS_BOX;
  a.box[0] = 1; a.box[1] = 2; a.box[2] = 30; a.box[3] = 40;
  a.attribute_count = 1;
  std::snprintf(a.attributes[0].name, SACCADE_NAME_SIZE, "attention");
  a.attributes[0].value = 0.5f;
  saccade_object_t& b = object_at(o, 1);
  b.id = -1;
  b.score = std::numeric_limits<float>::quiet_NaN();
  b.flags = SACCADE_OBJECT_HAS_POSITION;
  b.position[0] = 1.5f; b.position[1] = -2; b.position[2] = 0.25f;
  node->process({{objects}, {}, {}}, 1500);

  PacketRef vec = h.packets->vector(2, 2, true);
  vec->timestamp_ns = 2000;
  vec.vector()->data[0] = 0.125f;
  vec.vector()->data[1] = -4;
  std::snprintf(vec.vector()->names, SACCADE_NAME_SIZE, "pan");
  std::snprintf(vec.vector()->names + SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "tilt");
  PacketRef text = h.packets->text(3, "look \"left\"\n");
  text->timestamp_ns = 2000;
  node->process({{}, {vec}, {text}}, 2000);
  // The same text packet presented again (a non-trigger input under `latest`) is not repeated.
  node->process({{}, {}, {text}}, 2100);

  // Each line is on disk before stop (flushed as written).
  auto lines = read_lines(file);
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == json::parse(R"({"port":"objects","timestamp_ns":1500,"seq":7,
      "frame_id":"camera","objects":[
        {"id":3,"label":"cup","score":0.75,"box":[1.0,2.0,30.0,40.0],
         "attributes":{"attention":0.5}},
        {"id":-1,"label":"","score":null,"position":[1.5,-2.0,0.25],"attributes":{}}]})"));
  CHECK(lines[1] == json::parse(R"({"port":"vector","timestamp_ns":2000,"seq":0,"frame_id":"",
      "vector":[0.125,-4.0],"names":["pan","tilt"]})"));
  CHECK(lines[2]["port"] == "text");
  CHECK(lines[2]["text"] == "look \"left\"\n");
  node->stop();

  // A second start appends; a fresh instance truncates unless append = true.
  node->start();
  node->process({{}, {}, {text}}, 3000);
  node->stop();
  CHECK(read_lines(file).size() == 4);
  auto fresh = h.make(kJsonlWriterId, {{"path", file.string()}});
  fresh->process({{}, {}, {text}}, 0);
  fresh->stop();
  CHECK(read_lines(file).size() == 1);
  auto appending = h.make(kJsonlWriterId, {{"path", file.string()}, {"append", "true"}});
  appending->process({{}, {}, {text}}, 0);
  appending->stop();
  CHECK(read_lines(file).size() == 2);
}

TEST_CASE("jsonl_writer: an unwritable path is refused at start, naming it") {
  const fs::path dir = scratch_dir("jsonl_bad");
  write_text(dir / "plain", "a file");
  Harness h;
  try {
    h.make(kJsonlWriterId, {{"path", (dir / "plain/run.jsonl").string()}});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_IO);
    CHECK(contains(e.what(), "cannot create directory '" + (dir / "plain").string() + "'"));
  }
  fs::create_directories(dir / "folder.jsonl");
  try {
    h.make(kJsonlWriterId, {{"path", (dir / "folder.jsonl").string()}});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "cannot open '" + (dir / "folder.jsonl").string() +
                                 "' for writing: Is a directory"));
  }
}
