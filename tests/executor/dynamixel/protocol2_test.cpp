// Protocol 2.0 codec against the e-Manual's example packets (docs/dynamixel.md, Protocol 2.0),
// byte stuffing both ways, and the framer's resynchronisation and receive timeout.
#include "executor/dynamixel/protocol2.hpp"

#include <gtest/gtest.h>

#include <random>

namespace scara::executor::protocol2 {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::vector<PacketFramer::Frame> frames_of(const Bytes& bytes, PacketFramer::Mode mode = PacketFramer::Mode::resynchronise) {
  PacketFramer framer(mode);
  framer.feed(bytes);
  std::vector<PacketFramer::Frame> out;
  while (auto f = framer.next()) out.push_back(std::move(*f));
  return out;
}

TEST(Protocol2, Crc16OfTheManualsPing) {
  const Bytes ping{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01};
  EXPECT_EQ(crc16(ping), 0x4E19);
}

TEST(Protocol2, InstructionsAsTheManualShowsThem) {
  EXPECT_EQ(encode_ping(1), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E}));
  EXPECT_EQ(encode_ping(kBroadcastId), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x03, 0x00, 0x01, 0x31, 0x42}));
  EXPECT_EQ(encode_read(1, 132, 4), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00, 0x1D, 0x15}));
  const Bytes goal{0x00, 0x02, 0x00, 0x00};
  EXPECT_EQ(encode_write(1, 116, goal),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03, 0x74, 0x00, 0x00, 0x02, 0x00, 0x00, 0xCA, 0x89}));
  const Bytes ids{1, 2};
  EXPECT_EQ(encode_sync_read(132, 4, ids),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82, 0x84, 0x00, 0x04, 0x00, 0x01, 0x02, 0xCE, 0xFA}));
  const std::vector<SyncWriteEntry> entries{{1, {0x96, 0, 0, 0}}, {2, {0xAA, 0, 0, 0}}};
  EXPECT_EQ(protocol2::encode_sync_write(116, 4, entries),
            (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83, 0x74, 0x00, 0x04, 0x00, 0x01, 0x96, 0x00, 0x00, 0x00,
                   0x02, 0xAA, 0x00, 0x00, 0x00, 0x82, 0x87}));
  const std::vector<BulkReadEntry> bulk{{1, 144, 2}, {2, 146, 1}};
  EXPECT_EQ(encode_bulk_read(bulk), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x0D, 0x00, 0x92, 0x01, 0x90, 0x00, 0x02, 0x00,
                                           0x02, 0x92, 0x00, 0x01, 0x00, 0x1A, 0x05}));
}

TEST(Protocol2, StatusesAsTheManualShowsThem) {
  const Bytes ping_data{0x06, 0x04, 0x26};
  const Bytes ping_status{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x65, 0x5D};
  EXPECT_EQ(encode_status(1, 0, ping_data), ping_status);
  EXPECT_EQ(encode_status(1, 0, {}), (Bytes{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x04, 0x00, 0x55, 0x00, 0xA1, 0x0C}));
  const Bytes read_status{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6, 0x00, 0x00, 0x00, 0x8C, 0xC0};
  const Bytes bulk_1{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x06, 0x00, 0x55, 0x00, 0x77, 0x00, 0xC3, 0x69};
  const Bytes bulk_2{0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x05, 0x00, 0x55, 0x00, 0x24, 0x8B, 0xA9};
  Bytes stream = read_status;
  stream.insert(stream.end(), bulk_1.begin(), bulk_1.end());
  stream.insert(stream.end(), bulk_2.begin(), bulk_2.end());
  const auto frames = frames_of(stream);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_TRUE(frames[0].packet.is_status());
  EXPECT_EQ(frames[0].packet.parameters, (Bytes{0xA6, 0, 0, 0}));
  EXPECT_EQ(frames[1].packet.parameters, (Bytes{0x77, 0x00}));
  EXPECT_EQ(frames[2].packet.id, 2);
  EXPECT_EQ(frames[2].packet.parameters, (Bytes{0x24}));
}

TEST(Protocol2, ByteStuffingOnWriteAndUnstuffingOnRead) {
  const Bytes data{0xFF, 0xFF, 0xFD, 0x07};
  const Bytes packet = encode_write(3, 0x0100, data);
  // Address 00 01, then FF FF FD FD 07: LEN = instruction + 2 + 5 + CRC = 10.
  EXPECT_EQ(packet[5], 10);
  EXPECT_EQ(Bytes(packet.begin() + 10, packet.end() - 2), (Bytes{0xFF, 0xFF, 0xFD, 0xFD, 0x07}));
  const auto frames = frames_of(packet);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].packet.instruction, static_cast<std::uint8_t>(Instruction::write));
  EXPECT_EQ(frames[0].packet.parameters, (Bytes{0x00, 0x01, 0xFF, 0xFF, 0xFD, 0x07}));
  EXPECT_EQ(unstuff(stuff(Bytes{0xFF, 0xFF, 0xFD, 0xFD, 0xFF, 0xFF, 0xFD})), (Bytes{0xFF, 0xFF, 0xFD, 0xFD, 0xFF, 0xFF, 0xFD}));
  EXPECT_EQ(stuff(Bytes{0xFF, 0xFF, 0xFD, 0xFD}), (Bytes{0xFF, 0xFF, 0xFD, 0xFD, 0xFD}));
}

TEST(Protocol2, RandomPacketsRoundTrip) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> pick(0, 3);  // FF and FD often, to make stuffing happen
  for (int n = 0; n < 500; ++n) {
    Packet p{static_cast<std::uint8_t>(n % 253), n % 2 ? kStatusInstruction : std::uint8_t{0x03}, static_cast<std::uint8_t>(n % 8), {}};
    const int size = n % 40;
    for (int i = 0; i < size; ++i) {
      const int k = pick(random);
      p.parameters.push_back(k == 0 ? 0xFF : k == 1 ? 0xFD : static_cast<std::uint8_t>(byte(random)));
    }
    if (!p.is_status()) p.error = 0;
    const auto frames = frames_of(encode_packet(p));
    ASSERT_EQ(frames.size(), 1u) << n;
    EXPECT_EQ(frames[0].packet.parameters, p.parameters) << n;
    EXPECT_EQ(frames[0].packet.error, p.error) << n;
  }
}

TEST(Protocol2, ResynchronisesAfterGarbageFalseHeadersAndCorruptPackets) {
  const Bytes good = encode_status(2, 0, Bytes{0x1F, 0x08, 0, 0});
  Bytes damaged = encode_status(1, 0, Bytes{0xA6, 0, 0, 0});
  damaged[9] ^= 0x40;
  Bytes stream{0x00, 0xFF, 0x12, 0xFF, 0xFF, 0xFD, 0x00, 0xFD};  // garbage, then a header with ID FD
  stream.insert(stream.end(), damaged.begin(), damaged.end());
  stream.insert(stream.end(), good.begin(), good.end());
  PacketFramer framer;
  framer.feed(stream);
  const auto f = framer.next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->packet.id, 2);
  EXPECT_EQ(f->packet.parameters, (Bytes{0x1F, 0x08, 0, 0}));
  EXPECT_FALSE(framer.next());
  EXPECT_EQ(framer.corrupt_count(), 2u);  // the false header and the damaged status
  EXPECT_EQ(framer.pending_bytes(), 0u);
}

TEST(Protocol2, AHeaderSplitAcrossFeedsIsKept) {
  const Bytes packet = encode_ping(5);
  PacketFramer framer;
  framer.feed(std::span(packet).first(3));
  EXPECT_FALSE(framer.next());
  EXPECT_EQ(framer.pending_bytes(), 3u);
  framer.feed(std::span(packet).subspan(3));
  const auto f = framer.next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->packet.id, 5);
  EXPECT_EQ(framer.discarded_bytes(), 0u);
}

TEST(Protocol2, AServoConsumesABadCrcPacketWholeAndTimesOutAPartialOne) {
  Bytes bad = encode_read(3, 132, 4);
  bad.back() ^= 0x01;
  const Bytes ping = encode_ping(3);
  Bytes stream = bad;
  stream.insert(stream.end(), ping.begin(), ping.end());
  const auto frames = frames_of(stream, PacketFramer::Mode::consume);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_FALSE(frames[0].crc_ok);
  EXPECT_EQ(frames[0].packet.id, 3);
  EXPECT_TRUE(frames[1].crc_ok);

  PacketFramer servo(PacketFramer::Mode::consume);
  const Bytes read = encode_read(3, 132, 4);
  servo.feed(std::span(read).first(6), 0.0);
  servo.feed(ping, 0.5);  // the rest of the READ never came: dropped, the PING stands alone
  const auto f = servo.next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->packet.instruction, static_cast<std::uint8_t>(Instruction::ping));
  EXPECT_EQ(servo.timed_out_count(), 1u);
}

TEST(Protocol2, StatusErrorField) {
  EXPECT_EQ(describe_status_error(0), "none");
  EXPECT_EQ(describe_status_error(0x80), "alert (hardware error)");
  EXPECT_EQ(describe_status_error(0x83), "alert (hardware error)+CRC error");
  EXPECT_EQ(describe_status_error(0x04), "data range error");
  EXPECT_EQ(error_number(0x87), ErrorNumber::access);
}

}  // namespace
}  // namespace scara::executor::protocol2
