// Checks that C99 and C++20 compilers lay out saccade.h identically (every sizeof, offsetof and
// constant), that the layout matches hand-computed LP64 values, and that C code can drive the
// whole entry -> factory -> node -> host chain.
#include "abi_layout.h"

#include <doctest/doctest.h>

#include <cstring>
#include <string>

TEST_CASE("C99 and C++20 agree on every size, offset and constant of saccade.h") {
  const saccade_abi_fact_t* c = nullptr;
  const saccade_abi_fact_t* cxx = nullptr;
  const uint32_t nc = saccade_abi_facts_c(&c);
  const uint32_t ncxx = saccade_abi_facts_cxx(&cxx);
  REQUIRE(nc == ncxx);
  REQUIRE(nc > 200);
  for (uint32_t i = 0; i < nc; ++i) {
    CAPTURE(std::string(c[i].name));
    REQUIRE(std::strcmp(c[i].name, cxx[i].name) == 0);
    CHECK(c[i].value == cxx[i].value);
  }
}

#if defined(__LP64__)
// Independent expectation: the layout worked out by hand for LP64 (x86-64, AArch64). Changing any
// of these breaks every plugin already built, which is what this guards against.
TEST_CASE("layout matches the hand-computed LP64 values") {
  CHECK(sizeof(saccade_version_t) == 12);
  CHECK(offsetof(saccade_image_t, data) == 24);
  CHECK(offsetof(saccade_image_t, intrinsics) == 40);
  CHECK(sizeof(saccade_image_t) == 72);
  CHECK(sizeof(saccade_audio_t) == 24);
  CHECK(offsetof(saccade_points_t, data) == 40);
  CHECK(sizeof(saccade_attribute_t) == 36);
  // id 8, label 32, score, flags, box 16, position 12, count 4, 8 attributes of 36 = 368.
  CHECK(offsetof(saccade_object_t, attributes) == 80);
  CHECK(sizeof(saccade_object_t) == 368);
  CHECK(offsetof(saccade_packet_t, frame_id) == 32);
  CHECK(offsetof(saccade_packet_t, payload) == 96);
  CHECK(sizeof(saccade_packet_t) == 112);
  CHECK(sizeof(saccade_value_t) == 48);
  CHECK(offsetof(saccade_param_desc_t, default_value) == 24);
  CHECK(offsetof(saccade_param_desc_t, doc) == 128);
  CHECK(offsetof(saccade_host_t, log) == 32);
  CHECK(sizeof(saccade_host_t) == 32 + 15 * 8);
  CHECK(sizeof(saccade_node_t) == 16 + 6 * 8);
  CHECK(offsetof(saccade_entry_t, init) == 32);
  CHECK(sizeof(saccade_entry_t) == 56);
  // ABI 1.3 counters: value 8, name 32, doc 96; the table: struct_size padded to 8, 2 pointers.
  CHECK(offsetof(saccade_counter_t, name) == 8);
  CHECK(offsetof(saccade_counter_t, doc) == 40);
  CHECK(sizeof(saccade_counter_t) == 136);
  CHECK(offsetof(saccade_ext_counters_t, count) == 8);
  CHECK(sizeof(saccade_ext_counters_t) == 24);
  // ABI 1.4 threads: struct_size padded to 8, 1 pointer.
  CHECK(offsetof(saccade_ext_threads_t, count) == 8);
  CHECK(sizeof(saccade_ext_threads_t) == 16);
}
#endif

TEST_CASE("C code drives the entry, factory, node and host tables") {
  CHECK(saccade_abi_c_use() == SACCADE_ABI_C_USE_CHECKS);
}
