// The device link: fixed-layout binary UDP datagrams between the haptic host and the device
// controller (or fabric-device-emulator). The byte layout is documented in docs/device-protocol.md;
// every field is little-endian and written byte by byte, so the encoding does not depend on the
// host's endianness, padding or alignment.
//
// This header and protocol.cc use the standard library only (no Eigen, no sim), so the parser can
// be built alone into the libFuzzer target.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace fabric::client {

inline constexpr std::uint32_t kProtocolMagic = 0x44484246;  // "FBHD" as bytes on the wire
inline constexpr std::uint16_t kProtocolVersion = 1;
inline constexpr int kNumFingers = 2;  // slot 0: index, slot 1: thumb
inline constexpr int kTactileRows = 5;
inline constexpr int kTactileCols = 6;
inline constexpr int kTactileCells = kTactileRows * kTactileCols;

enum class PacketType : std::uint16_t {
  kDeviceState = 1,  // device -> host
  kHostCommand = 2,  // host -> device
};

// Device status bits (DeviceState::status).
inline constexpr std::uint32_t kDeviceEnabled = 1u << 0;  // the user has enabled force output
inline constexpr std::uint32_t kDeviceFault = 1u << 1;    // the controller reports a fault
inline constexpr std::uint32_t kIndexTracked = 1u << 2;   // finger slot 0 position is valid
inline constexpr std::uint32_t kThumbTracked = 1u << 3;   // finger slot 1 position is valid

// Host flags (HostCommand::flags).
inline constexpr std::uint32_t kHostNoDevice = 1u << 0;  // no device packet accepted yet
inline constexpr std::uint32_t kHostWatchdog = 1u << 1;  // device silent: force ramped down
inline constexpr std::uint32_t kHostSolveRejected = 1u
                                                    << 2;    // solve failed: zero force, recovering
inline constexpr std::uint32_t kHostForceClamped = 1u << 3;  // a finger force hit the clamp
inline constexpr std::uint32_t kHostRateLimited = 1u << 4;   // a finger force hit the rate limit
inline constexpr std::uint32_t kHostTactileSaturated = 1u << 5;  // an actuator is at full level
// the solver's energy guard corrected this period's step: force restarted from zero
inline constexpr std::uint32_t kHostEnergyCorrected = 1u << 6;

struct Vec3f64 {
  double x = 0.0, y = 0.0, z = 0.0;
};

// Device -> host: where the fingertips are.
struct DeviceState {
  std::uint32_t sequence = 0;                   // +1 per packet sent, wraps
  std::uint32_t status = 0;                     // kDevice* / k*Tracked bits
  std::uint64_t device_time_ns = 0;             // device clock when sampled (monotonic, any epoch)
  std::array<Vec3f64, kNumFingers> position{};  // fingertip end-effector, m (device frame)
  std::array<Vec3f64, kNumFingers> velocity{};  // m/s
};

// Host -> device: what to render.
struct HostCommand {
  std::uint32_t sequence = 0;
  std::uint32_t flags = 0;                   // kHost* bits
  std::uint64_t host_time_ns = 0;            // host clock when sent
  std::uint32_t echo_sequence = 0;           // sequence of the device packet this answers
  std::uint64_t echo_device_time_ns = 0;     // its device_time_ns: the device measures latency
  std::array<Vec3f64, kNumFingers> force{};  // force to apply to each fingertip, N
  // actuator levels per finger, row-major (5 rows x 6 columns), 0 = off, 255 = full force
  std::array<std::array<std::uint8_t, kTactileCells>, kNumFingers> tactile{};
};

inline constexpr std::size_t kHeaderSize = 24;
inline constexpr std::size_t kDeviceStateSize = kHeaderSize + 2 * kNumFingers * 3 * 8;  // 120
inline constexpr std::size_t kHostCommandSize =
    kHeaderSize + 4 + 4 + 8 + kNumFingers * 3 * 8 + kNumFingers * kTactileCells;  // 148
inline constexpr std::size_t kMaxDatagramSize = 512;  // receive buffer; anything longer is wrong

// Why a datagram was not accepted. Checks run in this order: header size, magic, version,
// type, exact size, numbers.
enum class DecodeError : std::uint8_t {
  kNone = 0,
  kWrongSize,  // no complete header, or not the fixed size of its packet type
  kWrongMagic,
  kWrongVersion,
  kWrongType,   // a valid header for the other direction, or an unknown type
  kNonFinite,   // a NaN or infinity in a position, velocity or force
  kOutOfRange,  // finite but physically absurd (|position| > 10 m, |velocity| > 100 m/s,
                // |force| > 1000 N): a corrupted float, never a real sample
};
inline constexpr int kNumDecodeErrors = 7;
const char* ToString(DecodeError error);

// Encoders write exactly k*Size bytes into `out` (which must hold that many) and return the size.
std::size_t Encode(const DeviceState& packet, std::span<std::uint8_t> out) noexcept;
std::size_t Encode(const HostCommand& packet, std::span<std::uint8_t> out) noexcept;

// Decoders check size, magic, version, type and every number; on any failure `out` is untouched.
DecodeError Decode(std::span<const std::uint8_t> bytes, DeviceState& out) noexcept;
DecodeError Decode(std::span<const std::uint8_t> bytes, HostCommand& out) noexcept;

}  // namespace fabric::client
