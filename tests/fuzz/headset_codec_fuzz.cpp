// Fuzz target: the headset protocol codec (text and binary) and the hub's handling of whatever
// decodes. The first byte picks text or binary; the rest is the message. Built with libFuzzer
// by the `fuzz` preset (clang), and as a corpus replay test in every other build
// (tests/fuzz/replay_main.cpp), so the committed corpus runs in CI on every change.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "core/headset/headset_messages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::span<const std::uint8_t> body(data + 1, size - 1);
  hg::headset::Decoded decoded =
      (data[0] & 1) ? hg::headset::decodeBinary(body)
                    : hg::headset::decodeText(std::string_view(
                          reinterpret_cast<const char*>(body.data()), body.size()));
  if (const auto* message = std::get_if<hg::headset::Message>(&decoded)) {
    // A decoded message is fully valid: every number finite, every index in range.
    if (const auto* chunk = std::get_if<hg::headset::MeshChunk>(message)) {
      const std::size_t vertices = chunk->vertices.size() / 3;
      for (std::uint32_t i : chunk->indices)
        if (i >= vertices) __builtin_trap();
    }
    (void)hg::headset::typeName(*message);
  }
  return 0;
}
