// Tests of the interactive training of saccade.classify.adaboost (input `teach`, the gist
// paper §4): the command grammar, rows of three separable classes taught frame by frame, a
// retrain that then classifies held-out rows correctly, a saved model byte-equal to the one the
// train extension (what `saccade train` drives) fits on the same rows, and what is refused.
#include "teach_session.hpp"

#include <saccade/test/harness.hpp>

#include <fstream>
#include <random>
#include <sstream>

using namespace saccade::test;
using saccade::classify::parse_teach_command;
using saccade::classify::TeachCommand;

namespace adaboost_teach_test {
const char* kId = "saccade.classify.adaboost";

std::string text_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.text());
  return std::string(p.text()->data, p.text()->length);
}

std::string file_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Rows of 5 features; the class decides one feature's range, the others are noise in [0, 1):
// kitchen x0 in [2, 3), hallway x2 in [2, 3), dining room x4 in [2, 3).
const std::vector<std::string> kClasses = {"kitchen", "hallway", "dining room"};
std::vector<float> row_of(uint32_t label, std::mt19937& rng) {
  std::uniform_real_distribution<float> noise(0.0f, 1.0f);
  std::vector<float> x(5);
  for (float& v : x) v = noise(rng);
  x[2 * label] += 2.0f;
  return x;
}

// Feeds frames to the node: each call one feature row and, when given, a teach packet.
struct Tour {
  Tour(Harness& harness, saccade::host::NodeInstance& instance) : h(harness), node(instance) {}
  Harness& h;
  saccade::host::NodeInstance& node;
  int64_t t = 0;
  uint64_t seq = 0;
  PacketRef last_teach;

  PacketRef say(const std::string& text) {
    PacketRef p = h.packets->text(h.next_pool++, text);
    p->timestamp_ns = t;
    p->seq = ++seq;
    last_teach = p;
    return p;
  }
  // One frame; `teach` as the runner gives it under sync latest (the newest packet, again).
  saccade::host::NodeInstance::Result frame(const std::vector<float>& x, const PacketRef& teach) {
    t += 100'000'000;
    return node.process({{h.vector(x)}, {}, teach ? std::vector<PacketRef>{teach}
                                                  : std::vector<PacketRef>{}},
                        t);
  }
};

// The train extension through the C ABI, as `saccade train` calls it.
void fit_by_extension(saccade::host::NodeInstance& node, Harness& h,
                      const std::vector<std::vector<float>>& rows,
                      const std::vector<uint32_t>& labels) {
  const saccade_node_t* raw = node.raw();
  const auto* ext =
      static_cast<const saccade_ext_train_t*>(raw->get_extension(raw, SACCADE_EXT_TRAIN));
  REQUIRE(ext);
  std::vector<const char*> names;
  for (const auto& c : kClasses) names.push_back(c.c_str());
  REQUIRE(ext->begin(raw, names.data(), uint32_t(names.size()), uint32_t(rows.size())) ==
          SACCADE_OK);
  for (size_t k = 0; k < rows.size(); ++k) {
    PacketRef v = h.vector(rows[k]);
    const saccade_packet_t* packets[] = {v.get()};
    const saccade_input_t inputs[3] = {{1, packets}, {0, nullptr}, {0, nullptr}};
    REQUIRE(ext->add(raw, inputs, 3, labels[k]) == SACCADE_OK);
  }
  REQUIRE(ext->fit(raw) == SACCADE_OK);
}

void save_by_extension(saccade::host::NodeInstance& node, const fs::path& file) {
  const saccade_node_t* raw = node.raw();
  const auto* ext =
      static_cast<const saccade_ext_state_t*>(raw->get_extension(raw, SACCADE_EXT_STATE));
  REQUIRE(ext);
  REQUIRE(ext->save(raw, file.c_str()) == SACCADE_OK);
}

size_t log_count(const Harness& h, const std::string& part) {
  size_t n = 0;
  for (const auto& line : h.logs) n += contains(line, part);
  return n;
}

TEST_CASE("teach grammar: labels, stop, retrain, in any case, a final period cut") {
  auto is_label = [](const std::string& line, const std::string& name) {
    const TeachCommand c = parse_teach_command(line);
    return c.kind == TeachCommand::label && c.name == name;
  };
  CHECK(is_label("this is the kitchen", "kitchen"));
  CHECK(is_label("This is the  living   room.", "living room"));
  CHECK(is_label("this is a hallway!", "hallway"));
  CHECK(is_label("this is Bob's office", "Bob's office"));
  CHECK(is_label("label dining room", "dining room"));
  CHECK(is_label("LABEL Room_A", "Room_A"));
  CHECK(parse_teach_command("stop").kind == TeachCommand::stop);
  CHECK(parse_teach_command(" Stop. ").kind == TeachCommand::stop);
  CHECK(parse_teach_command("retrain").kind == TeachCommand::retrain);
  CHECK(parse_teach_command("Train!").kind == TeachCommand::retrain);
  CHECK(parse_teach_command("this is").kind == TeachCommand::unknown);
  CHECK(parse_teach_command("label").kind == TeachCommand::unknown);
  CHECK(parse_teach_command("stop here").kind == TeachCommand::unknown);
  CHECK(parse_teach_command("hello robot").kind == TeachCommand::unknown);
}

TEST_CASE("adaboost teach: rows taught under three labels, retrained, saved, then recognized") {
  Harness h;
  const fs::path dir = scratch_dir("adaboost_teach");
  const fs::path saved = dir / "models" / "places.txt";
  fs::remove_all(dir / "models");
  auto node = h.make(kId, {{"rounds", "10"}, {"save_to", saved.string()}});
  Tour tour{h, *node};
  std::mt19937 rng(7);
  std::vector<std::vector<float>> taught;
  std::vector<uint32_t> taught_labels;

  // Untrained with save_to: frames give nothing (no error) until the first retrain.
  auto first = tour.frame(row_of(0, rng), PacketRef());
  CHECK(first.status == SACCADE_NO_OUTPUT);
  const char* sayings[] = {"this is the kitchen", "This is the hallway.", "label dining room"};
  for (uint32_t c = 0; c < 3; ++c) {
    PacketRef teach = tour.say(sayings[c]);
    for (int k = 0; k < 20; ++k) {  // the same packet comes again: applied once
      const auto x = row_of(c, rng);
      CHECK(tour.frame(x, teach).status == SACCADE_NO_OUTPUT);
      taught.push_back(x);
      taught_labels.push_back(c);
    }
    // "stop": the frame that brings it is not collected, nor those after it.
    PacketRef stop = tour.say("stop");
    for (int k = 0; k < 3; ++k) tour.frame(row_of((c + 1) % 3, rng), stop);
  }
  CHECK(log_count(h, "teach: collecting 'kitchen'") == 1);
  CHECK(log_count(h, "teach: collecting 'dining room'") == 1);
  CHECK(!fs::exists(saved));

  // Retrain; this frame is classified with the new model.
  auto retrained = tour.frame(row_of(1, rng), tour.say("retrain"));
  REQUIRE(retrained.status == SACCADE_OK);
  CHECK(text_of(retrained.outputs[0]) == "hallway");
  CHECK(log_count(h, "teach: trained on kitchen 20, hallway 20, dining room 20") == 1);
  REQUIRE(fs::exists(saved));

  // Held-out rows of every class, with the retrain packet still coming (not applied again).
  int correct = 0, total = 0;
  for (int k = 0; k < 30; ++k)
    for (uint32_t c = 0; c < 3; ++c) {
      auto r = tour.frame(row_of(c, rng), tour.last_teach);
      REQUIRE(r.status == SACCADE_OK);
      correct += text_of(r.outputs[0]) == kClasses[c];
      ++total;
    }
  CHECK(correct == total);
  CHECK(log_count(h, "teach: trained on") == 1);

  // The same rows through the train extension give the same model file, byte for byte.
  auto offline = h.make(kId, {{"rounds", "10"}});
  fit_by_extension(*offline, h, taught, taught_labels);
  save_by_extension(*offline, dir / "offline.txt");
  CHECK(file_text(saved) == file_text(dir / "offline.txt"));
  CHECK(contains(file_text(saved), "classes 3\nclass kitchen\nclass hallway\nclass dining room\n"));

  // Teaching goes on after a retrain: more kitchen rows, a second retrain refits on all 61.
  PacketRef more = tour.say("this is the kitchen");
  for (int k = 0; k < 1; ++k) tour.frame(row_of(0, rng), more);
  tour.frame(row_of(0, rng), tour.say("stop\nretrain"));
  CHECK(log_count(h, "teach: trained on kitchen 21, hallway 20, dining room 20") == 1);
}

TEST_CASE("adaboost teach: one label is not enough, noise is ignored, errors say what") {
  Harness h;
  auto node = h.make(kId, {{"rounds", "5"}});
  Tour tour{h, *node};
  std::mt19937 rng(3);
  // Without save_to and before any teach packet, an untrained node still refuses.
  try {
    tour.frame(row_of(0, rng), PacketRef());
    FAIL("an untrained node classified");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "no model: give param 'model' a model file, or train the node"));
  }
  PacketRef teach = tour.say("this is the kitchen");
  for (int k = 0; k < 5; ++k) CHECK(tour.frame(row_of(0, rng), teach).status == SACCADE_NO_OUTPUT);
  CHECK(tour.frame(row_of(0, rng), tour.say("mumble mumble\nretrain")).status == SACCADE_NO_OUTPUT);
  CHECK(log_count(h, "teach: ignored 'mumble mumble' (commands: this is the <label>") == 1);
  CHECK(log_count(h, "teach: retrain needs rows of at least 2 labels, has kitchen 6") == 1);
  // Still collecting kitchen (retrain does not stop it): a row of another width is refused.
  try {
    tour.frame({1, 2, 3}, teach);
    FAIL("a 3-value row was taught after 5-value rows");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "input 'features': 3 values, the first taught row had 5"));
  }
  tour.frame(row_of(0, rng), tour.say("this is the " + std::string(40, 'x')));
  CHECK(log_count(h, "is longer than 31 bytes (a score's name); ignored") == 1);
}

}  // namespace adaboost_teach_test
