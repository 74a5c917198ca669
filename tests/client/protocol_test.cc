#include "fabric/client/protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "fabric/client/packet_filter.h"

namespace fabric::client {
namespace {

DeviceState SampleDevice(std::uint32_t sequence) {
  DeviceState s;
  s.sequence = sequence;
  s.status = kDeviceEnabled | kIndexTracked;
  s.device_time_ns = 0x0102030405060708ull;
  s.position = {Vec3f64{0.1, -0.2, 0.3}, Vec3f64{1e-9, 2.5, -9.75}};
  s.velocity = {Vec3f64{-1.0, 0.5, 0.25}, Vec3f64{0.0, -0.0, 3.0}};
  return s;
}

std::vector<std::uint8_t> Bytes(const DeviceState& s) {
  std::vector<std::uint8_t> b(kDeviceStateSize);
  EXPECT_EQ(Encode(s, b), kDeviceStateSize);
  return b;
}

TEST(Protocol, DeviceStateRoundTripsBitExact) {
  const DeviceState in = SampleDevice(42);
  DeviceState out;
  ASSERT_EQ(Decode(Bytes(in), out), DecodeError::kNone);
  EXPECT_EQ(out.sequence, 42u);
  EXPECT_EQ(out.status, in.status);
  EXPECT_EQ(out.device_time_ns, in.device_time_ns);
  for (int k = 0; k < kNumFingers; ++k) {
    EXPECT_EQ(out.position[k].x, in.position[k].x);
    EXPECT_EQ(out.position[k].y, in.position[k].y);
    EXPECT_EQ(out.position[k].z, in.position[k].z);
    EXPECT_EQ(out.velocity[k].z, in.velocity[k].z);
  }
}

TEST(Protocol, HostCommandRoundTrips) {
  HostCommand in;
  in.sequence = 7;
  in.flags = kHostWatchdog | kHostForceClamped;
  in.host_time_ns = 123456789;
  in.echo_sequence = 41;
  in.echo_device_time_ns = 987654321;
  in.force = {Vec3f64{0.1, 0.2, -0.3}, Vec3f64{-1.5, 0, 2}};
  for (int i = 0; i < kTactileCells; ++i) {
    in.tactile[0][i] = static_cast<std::uint8_t>(i * 8);
    in.tactile[1][i] = static_cast<std::uint8_t>(255 - i);
  }
  std::vector<std::uint8_t> b(kHostCommandSize);
  ASSERT_EQ(Encode(in, b), kHostCommandSize);
  HostCommand out;
  ASSERT_EQ(Decode(b, out), DecodeError::kNone);
  EXPECT_EQ(out.sequence, 7u);
  EXPECT_EQ(out.flags, in.flags);
  EXPECT_EQ(out.host_time_ns, in.host_time_ns);
  EXPECT_EQ(out.echo_sequence, 41u);
  EXPECT_EQ(out.echo_device_time_ns, in.echo_device_time_ns);
  EXPECT_EQ(out.force[1].x, -1.5);
  EXPECT_EQ(out.force[0].z, -0.3);
  EXPECT_EQ(out.tactile, in.tactile);
}

TEST(Protocol, LayoutIsLittleEndianAsDocumented) {
  const std::vector<std::uint8_t> b = Bytes(SampleDevice(0x11223344));
  // magic "FBHD", version 1, type 1 (device state), sequence, little-endian
  EXPECT_EQ(b[0], 'F');
  EXPECT_EQ(b[1], 'B');
  EXPECT_EQ(b[2], 'H');
  EXPECT_EQ(b[3], 'D');
  EXPECT_EQ(b[4], 1);
  EXPECT_EQ(b[5], 0);
  EXPECT_EQ(b[6], 1);
  EXPECT_EQ(b[7], 0);
  EXPECT_EQ(b[8], 0x44);
  EXPECT_EQ(b[11], 0x11);
  EXPECT_EQ(b[16], 0x08);  // device time, lowest byte first
  // first coordinate 0.1 as an IEEE double: 0x3FB999999999999A, sign/exponent byte last
  EXPECT_EQ(b[24], 0x9A);
  EXPECT_EQ(b[31], 0x3F);
  EXPECT_EQ(kDeviceStateSize, 120u);
  EXPECT_EQ(kHostCommandSize, 148u);
}

TEST(Protocol, RejectsWrongSize) {
  const std::vector<std::uint8_t> b = Bytes(SampleDevice(1));
  DeviceState out;
  for (std::size_t n : {std::size_t{0}, std::size_t{10}, kHeaderSize, kDeviceStateSize - 1}) {
    EXPECT_EQ(Decode(std::span<const std::uint8_t>(b.data(), n), out), DecodeError::kWrongSize)
        << n;
  }
  std::vector<std::uint8_t> longer = b;
  longer.push_back(0);
  EXPECT_EQ(Decode(longer, out), DecodeError::kWrongSize);
}

TEST(Protocol, RejectsWrongMagicVersionAndType) {
  DeviceState out;
  std::vector<std::uint8_t> b = Bytes(SampleDevice(1));
  b[2] ^= 0x20;
  EXPECT_EQ(Decode(b, out), DecodeError::kWrongMagic);
  b = Bytes(SampleDevice(1));
  b[4] = 2;
  EXPECT_EQ(Decode(b, out), DecodeError::kWrongVersion);
  b = Bytes(SampleDevice(1));
  b[6] = 9;
  EXPECT_EQ(Decode(b, out), DecodeError::kWrongType);
  // a host command offered to the device-state decoder is the wrong type, not the wrong size
  HostCommand c;
  std::vector<std::uint8_t> hb(kHostCommandSize);
  Encode(c, hb);
  EXPECT_EQ(Decode(hb, out), DecodeError::kWrongType);
}

TEST(Protocol, RejectsNonFiniteAndAbsurdNumbersAndLeavesOutputAlone) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  DeviceState out = SampleDevice(99);
  for (double bad : {nan, inf, -inf}) {
    for (int field = 0; field < 12; ++field) {
      DeviceState s = SampleDevice(1);
      double* slots[12] = {&s.position[0].x, &s.position[0].y, &s.position[0].z, &s.velocity[0].x,
                           &s.velocity[0].y, &s.velocity[0].z, &s.position[1].x, &s.position[1].y,
                           &s.position[1].z, &s.velocity[1].x, &s.velocity[1].y, &s.velocity[1].z};
      *slots[field] = bad;
      EXPECT_EQ(Decode(Bytes(s), out), DecodeError::kNonFinite) << field;
    }
  }
  DeviceState far = SampleDevice(1);
  far.position[1].y = 11.0;  // 11 m: no fingertip is there
  EXPECT_EQ(Decode(Bytes(far), out), DecodeError::kOutOfRange);
  EXPECT_EQ(out.sequence, 99u);  // untouched by every rejection

  HostCommand c;
  c.force[1].z = nan;
  std::vector<std::uint8_t> hb(kHostCommandSize);
  Encode(c, hb);
  HostCommand hout;
  EXPECT_EQ(Decode(hb, hout), DecodeError::kNonFinite);
}

TEST(PacketFilter, CountsAndDropsDuplicatesAndStalePackets) {
  PacketFilter<DeviceState> filter;
  DeviceState out;
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(10)), out), Verdict::kAccepted);
  EXPECT_EQ(out.sequence, 10u);
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(10)), out), Verdict::kDuplicate);
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(9)), out), Verdict::kStale);
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(12)), out), Verdict::kAccepted);
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(11)), out), Verdict::kStale);
  EXPECT_EQ(out.sequence, 12u);
  std::vector<std::uint8_t> bad = Bytes(SampleDevice(13));
  bad[0] = 0;
  DecodeError why = DecodeError::kNone;
  EXPECT_EQ(filter.Offer(bad, out, &why), Verdict::kMalformed);
  EXPECT_EQ(why, DecodeError::kWrongMagic);
  EXPECT_EQ(out.sequence, 12u);
  const LinkCounters& c = filter.counters();
  EXPECT_EQ(c.received, 6u);
  EXPECT_EQ(c.accepted, 2u);
  EXPECT_EQ(c.duplicate, 1u);
  EXPECT_EQ(c.stale, 2u);
  EXPECT_EQ(c.malformed[static_cast<int>(DecodeError::kWrongMagic)], 1u);
  EXPECT_EQ(c.dropped(), 4u);
}

TEST(PacketFilter, SequenceWrapIsForwardAndResyncAcceptsARestartedDevice) {
  EXPECT_TRUE(SequenceNewer(0, 0xFFFFFFFFu));
  EXPECT_FALSE(SequenceNewer(0xFFFFFFFFu, 0));
  PacketFilter<DeviceState> filter;
  DeviceState out;
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(0xFFFFFFFEu)), out), Verdict::kAccepted);
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(1)), out), Verdict::kAccepted);
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(0xFFFFFFFFu)), out), Verdict::kStale);
  // the device restarts at 0: stale until the host resyncs (after its watchdog expired)
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(0)), out), Verdict::kStale);
  filter.Resync();
  EXPECT_EQ(filter.Offer(Bytes(SampleDevice(0)), out), Verdict::kAccepted);
  EXPECT_EQ(filter.counters().resyncs, 1u);
}

}  // namespace
}  // namespace fabric::client
