#include "fabric/client/protocol.h"

#include <bit>
#include <cmath>
#include <cstring>

namespace fabric::client {

const char* ToString(DecodeError error) {
  switch (error) {
    case DecodeError::kNone:
      return "ok";
    case DecodeError::kWrongSize:
      return "wrong_size";
    case DecodeError::kWrongMagic:
      return "wrong_magic";
    case DecodeError::kWrongVersion:
      return "wrong_version";
    case DecodeError::kWrongType:
      return "wrong_type";
    case DecodeError::kNonFinite:
      return "non_finite";
    case DecodeError::kOutOfRange:
      return "out_of_range";
  }
  return "?";
}

namespace {

constexpr double kMaxPosition = 10.0;   // m
constexpr double kMaxVelocity = 100.0;  // m/s
constexpr double kMaxForce = 1000.0;    // N

// little-endian writer and reader over a byte span whose size the caller has checked
class Writer {
 public:
  explicit Writer(std::uint8_t* p) : p_(p) {}
  void U8(std::uint8_t v) { *p_++ = v; }
  void U16(std::uint16_t v) { Bytes(v, 2); }
  void U32(std::uint32_t v) { Bytes(v, 4); }
  void U64(std::uint64_t v) { Bytes(v, 8); }
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  void Vec(const Vec3f64& v) {
    F64(v.x);
    F64(v.y);
    F64(v.z);
  }

 private:
  void Bytes(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) *p_++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  std::uint8_t* p_;
};

class Reader {
 public:
  explicit Reader(const std::uint8_t* p) : p_(p) {}
  std::uint8_t U8() { return *p_++; }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Bytes(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Bytes(4)); }
  std::uint64_t U64() { return Bytes(8); }
  double F64() { return std::bit_cast<double>(U64()); }
  Vec3f64 Vec() {
    Vec3f64 v;
    v.x = F64();
    v.y = F64();
    v.z = F64();
    return v;
  }

 private:
  std::uint64_t Bytes(int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(*p_++) << (8 * i);
    return v;
  }
  const std::uint8_t* p_;
};

// common header: magic u32 | version u16 | type u16 | sequence u32 | status/flags u32 | time u64
void WriteHeader(Writer& w, PacketType type, std::uint32_t sequence, std::uint32_t bits,
                 std::uint64_t time_ns) {
  w.U32(kProtocolMagic);
  w.U16(kProtocolVersion);
  w.U16(static_cast<std::uint16_t>(type));
  w.U32(sequence);
  w.U32(bits);
  w.U64(time_ns);
}

// checks everything the header can say, in the documented order
DecodeError CheckHeader(std::span<const std::uint8_t> bytes, PacketType want, std::size_t size) {
  if (bytes.size() < kHeaderSize) return DecodeError::kWrongSize;
  Reader r(bytes.data());
  if (r.U32() != kProtocolMagic) return DecodeError::kWrongMagic;
  if (r.U16() != kProtocolVersion) return DecodeError::kWrongVersion;
  if (r.U16() != static_cast<std::uint16_t>(want)) return DecodeError::kWrongType;
  // the exact size is checked last: it depends on the version and the type
  if (bytes.size() != size) return DecodeError::kWrongSize;
  return DecodeError::kNone;
}

DecodeError CheckVec(const Vec3f64& v, double limit) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
    return DecodeError::kNonFinite;
  }
  if (std::fabs(v.x) > limit || std::fabs(v.y) > limit || std::fabs(v.z) > limit) {
    return DecodeError::kOutOfRange;
  }
  return DecodeError::kNone;
}

}  // namespace

std::size_t Encode(const DeviceState& p, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kDeviceStateSize) return 0;
  Writer w(out.data());
  WriteHeader(w, PacketType::kDeviceState, p.sequence, p.status, p.device_time_ns);
  for (int k = 0; k < kNumFingers; ++k) {
    w.Vec(p.position[k]);
    w.Vec(p.velocity[k]);
  }
  return kDeviceStateSize;
}

std::size_t Encode(const HostCommand& p, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kHostCommandSize) return 0;
  Writer w(out.data());
  WriteHeader(w, PacketType::kHostCommand, p.sequence, p.flags, p.host_time_ns);
  w.U32(p.echo_sequence);
  w.U32(0);  // reserved, keeps the 64-bit fields 8-byte aligned in the datagram
  w.U64(p.echo_device_time_ns);
  for (int k = 0; k < kNumFingers; ++k) w.Vec(p.force[k]);
  for (int k = 0; k < kNumFingers; ++k) {
    for (std::uint8_t level : p.tactile[k]) w.U8(level);
  }
  return kHostCommandSize;
}

DecodeError Decode(std::span<const std::uint8_t> bytes, DeviceState& out) noexcept {
  const DecodeError header = CheckHeader(bytes, PacketType::kDeviceState, kDeviceStateSize);
  if (header != DecodeError::kNone) return header;
  Reader r(bytes.data() + 8);
  DeviceState p;
  p.sequence = r.U32();
  p.status = r.U32();
  p.device_time_ns = r.U64();
  for (int k = 0; k < kNumFingers; ++k) {
    p.position[k] = r.Vec();
    p.velocity[k] = r.Vec();
  }
  // a non-finite anywhere is reported before an out-of-range one
  DecodeError worst = DecodeError::kNone;
  for (int k = 0; k < kNumFingers; ++k) {
    for (DecodeError e :
         {CheckVec(p.position[k], kMaxPosition), CheckVec(p.velocity[k], kMaxVelocity)}) {
      if (e == DecodeError::kNonFinite) return e;
      if (e != DecodeError::kNone) worst = e;
    }
  }
  if (worst != DecodeError::kNone) return worst;
  out = p;
  return DecodeError::kNone;
}

DecodeError Decode(std::span<const std::uint8_t> bytes, HostCommand& out) noexcept {
  const DecodeError header = CheckHeader(bytes, PacketType::kHostCommand, kHostCommandSize);
  if (header != DecodeError::kNone) return header;
  Reader r(bytes.data() + 8);
  HostCommand p;
  p.sequence = r.U32();
  p.flags = r.U32();
  p.host_time_ns = r.U64();
  p.echo_sequence = r.U32();
  r.U32();  // reserved
  p.echo_device_time_ns = r.U64();
  for (int k = 0; k < kNumFingers; ++k) p.force[k] = r.Vec();
  for (int k = 0; k < kNumFingers; ++k) {
    for (std::uint8_t& level : p.tactile[k]) level = r.U8();
  }
  DecodeError worst = DecodeError::kNone;
  for (int k = 0; k < kNumFingers; ++k) {
    const DecodeError e = CheckVec(p.force[k], kMaxForce);
    if (e == DecodeError::kNonFinite) return e;
    if (e != DecodeError::kNone) worst = e;
  }
  if (worst != DecodeError::kNone) return worst;
  out = p;
  return DecodeError::kNone;
}

}  // namespace fabric::client
