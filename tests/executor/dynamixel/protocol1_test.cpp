// Protocol 1.0 codec against the e-Manual's example packets (listed in docs/dynamixel.md).
#include "executor/dynamixel/protocol1.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace scara::executor {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(Protocol, ChecksumOfTheManualsWriteExample) {
  const Bytes packet{0xFF, 0xFF, 0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA, 0xDC};
  EXPECT_EQ(packet_checksum(std::span(packet).subspan(2, 6)), 0xDC);
  EXPECT_EQ(encode_write(1, 0x0C, Bytes{0x64, 0xAA}), packet);
}

TEST(Protocol, PingAndReadMatchTheManual) {
  EXPECT_EQ(encode_ping(1), (Bytes{0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB}));
  // READ Present Temperature (43, 1 byte) of ID 1.
  EXPECT_EQ(encode_read(1, 0x2B, 1), (Bytes{0xFF, 0xFF, 0x01, 0x04, 0x02, 0x2B, 0x01, 0xCC}));
}

TEST(Protocol, SyncWriteMatchesTheCapturedPacket) {
  const std::vector<SyncWriteEntry> entries{{1, {0x00, 0x02, 0x64, 0x00}}, {2, {0x00, 0x02, 0x64, 0x00}}};
  const Bytes expected{0xFF, 0xFF, 0xFE, 0x0E, 0x83, 0x1E, 0x04, 0x01, 0x00, 0x02,
                       0x64, 0x00, 0x02, 0x00, 0x02, 0x64, 0x00, 0x7F};
  EXPECT_EQ(encode_sync_write(0x1E, 4, entries), expected);
}

TEST(Protocol, BulkReadLayout) {
  const std::vector<BulkReadEntry> entries{{1, 36, 2}, {2, 43, 1}};
  const Bytes bytes = encode_bulk_read(entries);
  const Bytes params(bytes.begin() + 5, bytes.end() - 1);
  EXPECT_EQ(bytes[2], kBroadcastId);
  EXPECT_EQ(bytes[4], 0x92);
  EXPECT_EQ(params, (Bytes{0x00, 2, 1, 36, 1, 2, 43}));
  EXPECT_EQ(bytes[3], params.size() + 2);
}

TEST(Protocol, ParsesTheManualsStatusReplies) {
  PacketParser parser;
  parser.feed(Bytes{0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB,  // temperature 32 C
                    0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC});      // PING reply
  auto first = parser.next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->id, 1);
  EXPECT_EQ(first->code, 0);
  EXPECT_EQ(first->parameters, Bytes{0x20});
  auto second = parser.next();
  ASSERT_TRUE(second);
  EXPECT_TRUE(second->parameters.empty());
  EXPECT_FALSE(parser.next());
  EXPECT_EQ(parser.corrupt_count(), 0u);
}

TEST(Protocol, WaitsForAPacketSplitAcrossReads) {
  PacketParser parser;
  const Bytes reply{0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB};
  for (std::size_t i = 0; i + 1 < reply.size(); ++i) {
    parser.feed(std::span(reply).subspan(i, 1));
    EXPECT_FALSE(parser.next()) << "after byte " << i;
  }
  parser.feed(std::span(reply).subspan(reply.size() - 1));
  EXPECT_TRUE(parser.next());
}

TEST(Protocol, ResynchronisesAfterGarbageAndCorruptPackets) {
  PacketParser parser;
  // Garbage, a false header with a bad checksum, a lone FF, then a valid packet behind FF FF FF.
  parser.feed(Bytes{0x13, 0x37, 0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0x00, 0xFF});
  EXPECT_FALSE(parser.next());
  parser.feed(Bytes{0xFF, 0xFF, 0x02, 0x02, 0x00, 0xFB});
  auto p = parser.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->id, 2);
  EXPECT_GE(parser.corrupt_count(), 1u);
  EXPECT_GE(parser.discarded_bytes(), 2u);
  EXPECT_EQ(parser.pending_bytes(), 0u);
}

TEST(Protocol, FindsAPacketHiddenInsideACorruptOne) {
  PacketParser parser;
  // A header whose LEN claims more bytes than arrive before a real packet: the checksum of
  // the false packet fails and the scan finds the real one inside it.
  const Bytes real = encode_ping(3);
  Bytes stream{0xFF, 0xFF, 0x07, 0x08, 0x00};
  stream.insert(stream.end(), real.begin(), real.end());
  stream.push_back(0x00);
  parser.feed(stream);
  auto p = parser.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->id, 3);
  EXPECT_EQ(p->code, static_cast<std::uint8_t>(Instruction::ping));
}

TEST(Protocol, NamesEveryErrorBit) {
  EXPECT_EQ(describe_status_error(0), "none");
  EXPECT_EQ(describe_status_error(0x01), "input voltage");
  EXPECT_EQ(describe_status_error(0x02), "angle limit");
  EXPECT_EQ(describe_status_error(0x04), "overheating");
  EXPECT_EQ(describe_status_error(0x08), "range");
  EXPECT_EQ(describe_status_error(0x10), "checksum");
  EXPECT_EQ(describe_status_error(0x20), "overload");
  EXPECT_EQ(describe_status_error(0x40), "instruction");
  EXPECT_EQ(describe_status_error(0x24), "overheating+overload");
}

TEST(Protocol, TimeoutsScaleWithBaudAndLength) {
  EXPECT_DOUBLE_EQ(wire_time_us(28, 1000000), 280.0);  // SYNC_WRITE of 4 servos at 1 Mbps
  EXPECT_DOUBLE_EQ(wire_time_us(1, 57600), 10.0 * 1e6 / 57600);
  const ReplyTiming fast{1000000, 10, 1000};
  EXPECT_DOUBLE_EQ(reply_timeout_us(8, 8, fast), 160.0 + 10 + 1000);
  const ReplyTiming slow{57600, 500, 1000};
  EXPECT_GT(reply_timeout_us(8, 8, slow), reply_timeout_us(8, 8, fast) + 2000);
  EXPECT_GT(reply_timeout_us(8, 40, fast), reply_timeout_us(8, 8, fast));
}

// The servo's side: no resynchronisation inside a packet, and a receive timeout.
TEST(InstructionReceiver, ConsumesAPacketWithABadChecksumWholeAndFlagsIt) {
  InstructionReceiver receiver;
  std::vector<std::uint8_t> bytes = encode_read(2, 36, 2);
  bytes.back() ^= 0x01;
  receiver.feed(bytes, 0);
  auto frame = receiver.next();
  ASSERT_TRUE(frame);
  EXPECT_FALSE(frame->checksum_ok);
  EXPECT_EQ(frame->packet.id, 2);
  EXPECT_EQ(frame->packet.code, static_cast<std::uint8_t>(Instruction::read));
  // A length byte too large swallows the pings behind it: a real servo never finds them.
  std::vector<std::uint8_t> long_packet = {0xFF, 0xFF, 0x01, 0x0E, 0x03};
  for (int i = 0; i < 2; ++i) {
    const std::vector<std::uint8_t> ping = encode_ping(1);
    long_packet.insert(long_packet.end(), ping.begin(), ping.end());
  }
  long_packet.push_back(0x00);  // LEN 14: code, two pings, checksum
  receiver.feed(long_packet, 0.01);
  frame = receiver.next();
  ASSERT_TRUE(frame);
  EXPECT_FALSE(frame->checksum_ok);
  EXPECT_FALSE(receiver.next()) << "no ping found inside";
  receiver.feed(encode_ping(1), 0.02);
  frame = receiver.next();
  ASSERT_TRUE(frame);
  EXPECT_TRUE(frame->checksum_ok);
  EXPECT_EQ(frame->packet.code, static_cast<std::uint8_t>(Instruction::ping));
}

TEST(InstructionReceiver, DropsAPartialPacketAfterTheReceiveTimeout) {
  InstructionReceiver receiver;
  receiver.feed(std::vector<std::uint8_t>{0xFF, 0xFF, 0x01, 0xC8, 0x03, 0x18}, 0);  // LEN 200, six bytes sent
  receiver.feed(encode_ping(1), 0.05);
  EXPECT_FALSE(receiver.next()) << "within 100 ms the ping is part of the packet";
  receiver.feed(encode_ping(2), 0.05 + InstructionReceiver::kReceiveTimeoutS + 0.01);
  auto frame = receiver.next();
  ASSERT_TRUE(frame);
  EXPECT_TRUE(frame->checksum_ok);
  EXPECT_EQ(frame->packet.id, 2);
  EXPECT_FALSE(receiver.next()) << "the swallowed ping is gone, not answered late";
  EXPECT_EQ(receiver.timed_out_count(), 1u);
}

}  // namespace
}  // namespace scara::executor
