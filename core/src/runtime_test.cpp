// Tests of the packet runtime: pooling, reference counting, payload layouts.
#include <saccade/host/runtime.hpp>

#include <doctest/doctest.h>

#include <cstring>

using namespace saccade::host;

TEST_CASE("a released packet's buffer is reused by the next allocation of its pool") {
  PacketFactory f;
  const uint8_t* first = nullptr;
  {
    PacketRef p = f.image(1, 64, 48, SACCADE_PIXEL_GRAY8);
    first = p.image()->data;
    CHECK(f.stats(1).live == 1);
  }
  CHECK(f.stats(1).live == 0);
  for (int i = 0; i < 100; ++i) {
    PacketRef p = f.image(1, 64, 48, SACCADE_PIXEL_GRAY8);
    CHECK(p.image()->data == first);
  }
  CHECK(f.stats(1).allocations == 101);
  CHECK(f.stats(1).heap_allocations == 1);
  // Another pool does not share buffers.
  PacketRef other = f.image(2, 64, 48, SACCADE_PIXEL_GRAY8);
  CHECK(f.stats(2).heap_allocations == 1);
  CHECK(f.total_stats().allocations == 102);
}

TEST_CASE("retained packets stay alive until the last reference goes") {
  PacketFactory f;
  PacketRef a = f.text(7, std::string("kitchen"));
  PacketRef b = a;  // second reference
  PacketRef c = PacketRef::share(a.get());
  CHECK(f.stats(7).live == 1);
  a = PacketRef();
  b = PacketRef();
  CHECK(f.stats(7).live == 1);
  CHECK(std::string(c.text()->data) == "kitchen");
  CHECK(c.text()->length == 7);
  c = PacketRef();
  CHECK(f.stats(7).live == 0);
  // Two packets alive at once need two buffers.
  PacketRef x = f.text(7, uint32_t(4)), y = f.text(7, uint32_t(4));
  CHECK(x.text()->data != y.text()->data);
  CHECK(f.stats(7).heap_allocations == 2);
}

TEST_CASE("image rows are padded to the requested alignment") {
  PacketFactory f;
  PacketRef p = f.image(1, 5, 3, SACCADE_PIXEL_RGB8, 16);
  CHECK(p.image()->stride == 16);  // 15 bytes of pixels padded to 16
  CHECK(p.image()->width == 5);
  CHECK(p.image()->format == SACCADE_PIXEL_RGB8);
  PacketRef q = f.image(1, 5, 3, SACCADE_PIXEL_GRAY32F);
  CHECK(q.image()->stride == 20);
  CHECK(std::strcmp(q->type, SACCADE_TYPE_IMAGE) == 0);
  CHECK(q.audio() == nullptr);
  CHECK_THROWS_WITH_AS(f.image(1, 0, 3, SACCADE_PIXEL_GRAY8), "image size 0x3 is empty",
                       std::invalid_argument);
  CHECK_THROWS_AS(f.image(1, 2, 2, 99), std::invalid_argument);
}

TEST_CASE("point layouts follow the requested fields") {
  PacketFactory f;
  PacketRef xyz = f.points(1, 10, 1, 0);
  CHECK(xyz.points()->point_stride == 12);
  CHECK(xyz.points()->count == 10);
  PacketRef all = f.points(2, 4, 3, SACCADE_POINT_INTENSITY | SACCADE_POINT_RGB | SACCADE_POINT_RING);
  const saccade_points_t& p = *all.points();
  CHECK(p.count == 12);
  CHECK(p.offset_intensity == 12);
  CHECK(p.offset_rgb == 16);
  CHECK(p.offset_ring == 20);
  CHECK(p.point_stride == 24);
  CHECK_THROWS_AS(f.points(3, 1, 1, 1u << 7), std::invalid_argument);
}

TEST_CASE("vectors, objects, audio and blobs") {
  PacketFactory f;
  PacketRef v = f.vector(1, 3, true);
  CHECK(v.vector()->count == 3);
  REQUIRE(v.vector()->names != nullptr);
  CHECK(v.vector()->names[2 * SACCADE_NAME_SIZE] == 0);
  PacketRef o = f.objects(2, 5);
  CHECK(o.objects()->count == 0);
  CHECK(o.objects()->capacity == 5);
  CHECK(o.objects()->item_size == sizeof(saccade_object_t));
  PacketRef a = f.audio(3, 44100, 2, 1455);
  CHECK(a.audio()->frames == 1455);
  CHECK(a.audio()->channels == 2);
  PacketRef b = f.blob(4, "org.example.thing", 10);
  CHECK(std::string(b->type) == "org.example.thing");
  CHECK(b.blob()->size == 10);
  CHECK(v.blob() == nullptr);
}

TEST_CASE("pixel format names round-trip") {
  for (int32_t fmt = SACCADE_PIXEL_GRAY8; fmt <= SACCADE_PIXEL_DEPTH32F; ++fmt) {
    CHECK(parse_pixel_format(pixel_format_name(fmt)) == fmt);
    CHECK(bytes_per_pixel(fmt) > 0);
  }
  CHECK(parse_pixel_format("depth16") == SACCADE_PIXEL_DEPTH16);
  CHECK(parse_pixel_format("nonsense") == SACCADE_PIXEL_UNKNOWN);
  CHECK(bytes_per_pixel(SACCADE_PIXEL_DEPTH16) == 2);
  CHECK(std::string(status_name(SACCADE_ERROR_BAD_INPUT)) == "SACCADE_ERROR_BAD_INPUT");
}
