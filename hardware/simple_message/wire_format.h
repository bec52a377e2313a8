#pragma once
// Little-endian int32/float32 reading and writing, independent of the host's byte order
// (simple_message is little-endian on the wire, docs/hardware.md). Internal to the codec.

#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

namespace cb::hardware::sm::wire {

inline void PutU32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
inline void PutI32(std::vector<uint8_t>* out, int32_t v) { PutU32(out, static_cast<uint32_t>(v)); }
inline void PutF32(std::vector<uint8_t>* out, float v) { PutU32(out, std::bit_cast<uint32_t>(v)); }

inline uint32_t GetU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}
inline int32_t GetI32(const uint8_t* p) { return static_cast<int32_t>(GetU32(p)); }
inline float GetF32(const uint8_t* p) { return std::bit_cast<float>(GetU32(p)); }

}  // namespace cb::hardware::sm::wire
