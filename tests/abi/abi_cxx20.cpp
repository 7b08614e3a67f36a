// saccade.h compiled as C++20 (-Wall -Wextra -pedantic -Werror), with the layout as this C++
// compiler sees it exported for comparison with the C99 translation unit.
#include "abi_layout.h"

#include <cstdint>
#include <type_traits>

// Everything that crosses the boundary must be a C-compatible type in C++ as well.
static_assert(std::is_standard_layout_v<saccade_image_t> && std::is_trivial_v<saccade_image_t>);
static_assert(std::is_standard_layout_v<saccade_host_t> && std::is_trivial_v<saccade_host_t>);
static_assert(std::is_standard_layout_v<saccade_packet_t> && std::is_trivial_v<saccade_packet_t>);
static_assert(std::is_standard_layout_v<saccade_entry_t> && std::is_trivial_v<saccade_entry_t>);
static_assert(std::is_standard_layout_v<saccade_node_descriptor_t>);
static_assert(std::is_standard_layout_v<saccade_counter_t> && std::is_trivial_v<saccade_counter_t>);
static_assert(std::is_standard_layout_v<saccade_ext_counters_t> &&
              std::is_trivial_v<saccade_ext_counters_t>);
static_assert(std::is_standard_layout_v<saccade_ext_threads_t> &&
              std::is_trivial_v<saccade_ext_threads_t>);
static_assert(std::is_same_v<saccade_status_t, std::int32_t>);

namespace {
constexpr saccade_abi_fact_t facts[] = {SACCADE_ABI_FACTS};
}  // namespace

extern "C" uint32_t saccade_abi_facts_cxx(const saccade_abi_fact_t** out) {
  *out = facts;
  return static_cast<uint32_t>(sizeof facts / sizeof facts[0]);
}
