#include "executor/dynamixel/protocol1.hpp"

#include <algorithm>
#include <array>
#include <cassert>

namespace scara::executor {

std::string instruction_name(std::uint8_t code) {
  switch (static_cast<Instruction>(code)) {
    case Instruction::ping: return "PING";
    case Instruction::read: return "READ";
    case Instruction::write: return "WRITE";
    case Instruction::reg_write: return "REG_WRITE";
    case Instruction::action: return "ACTION";
    case Instruction::factory_reset: return "FACTORY_RESET";
    case Instruction::sync_write: return "SYNC_WRITE";
    case Instruction::bulk_read: return "BULK_READ";
  }
  return "unknown";
}

std::string describe_status_error(std::uint8_t error) {
  static constexpr std::array<std::pair<std::uint8_t, const char*>, 7> kNames{{
      {kErrorInputVoltage, "input voltage"},
      {kErrorAngleLimit, "angle limit"},
      {kErrorOverheating, "overheating"},
      {kErrorRange, "range"},
      {kErrorChecksum, "checksum"},
      {kErrorOverload, "overload"},
      {kErrorInstruction, "instruction"},
  }};
  std::string text;
  auto add = [&text](const char* name) {
    if (!text.empty()) text.push_back('+');
    text.append(name);
  };
  for (const auto& [bit, name] : kNames)
    if (error & bit) add(name);
  if (error & 0x80) add("bit 7");
  return text.empty() ? "none" : text;
}

std::uint8_t packet_checksum(std::span<const std::uint8_t> id_to_last_parameter) {
  unsigned sum = 0;
  for (std::uint8_t b : id_to_last_parameter) sum += b;
  return static_cast<std::uint8_t>(~sum & 0xFF);
}

namespace {

// Header, ID, LEN and the code: the bytes before the parameters.
constexpr std::size_t kPrefixBytes = 5;

// Starts a packet in out (its contents replaced, its capacity kept); end_packet fills in LEN.
void begin_packet(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint8_t code) {
  out.assign({0xFF, 0xFF, id, 0, code});
}

void end_packet(std::vector<std::uint8_t>& out) {
  assert(out.size() - kPrefixBytes <= kMaxParameters);
  out[3] = static_cast<std::uint8_t>(out.size() - kPrefixBytes + 2);  // parameters, code and checksum
  out.push_back(packet_checksum(std::span(out).subspan(2)));
}

}  // namespace

std::vector<std::uint8_t> encode_packet(const Packet& packet) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(packet.wire_size());
  begin_packet(bytes, packet.id, packet.code);
  bytes.insert(bytes.end(), packet.parameters.begin(), packet.parameters.end());
  end_packet(bytes);
  return bytes;
}

std::vector<std::uint8_t> encode_ping(std::uint8_t id) {
  return encode_packet({id, static_cast<std::uint8_t>(Instruction::ping), {}});
}

void encode_read(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint8_t address, std::uint8_t length) {
  begin_packet(out, id, static_cast<std::uint8_t>(Instruction::read));
  out.push_back(address);
  out.push_back(length);
  end_packet(out);
}

std::vector<std::uint8_t> encode_read(std::uint8_t id, std::uint8_t address, std::uint8_t length) {
  std::vector<std::uint8_t> out;
  encode_read(out, id, address, length);
  return out;
}

std::vector<std::uint8_t> encode_write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) {
  Packet p{id, static_cast<std::uint8_t>(Instruction::write), {address}};
  p.parameters.insert(p.parameters.end(), data.begin(), data.end());
  return encode_packet(p);
}

void encode_sync_write(std::vector<std::uint8_t>& out, std::uint8_t address, std::uint8_t data_length,
                       std::span<const SyncWriteEntry> entries) {
  begin_packet(out, kBroadcastId, static_cast<std::uint8_t>(Instruction::sync_write));
  out.push_back(address);
  out.push_back(data_length);
  for (const SyncWriteEntry& e : entries) {
    assert(e.data.size() == data_length);
    out.push_back(e.id);
    out.insert(out.end(), e.data.begin(), e.data.end());
  }
  end_packet(out);
}

std::vector<std::uint8_t> encode_sync_write(std::uint8_t address, std::uint8_t data_length,
                                            std::span<const SyncWriteEntry> entries) {
  std::vector<std::uint8_t> out;
  encode_sync_write(out, address, data_length, entries);
  return out;
}

std::vector<std::uint8_t> encode_bulk_read(std::span<const BulkReadEntry> entries) {
  Packet p{kBroadcastId, static_cast<std::uint8_t>(Instruction::bulk_read), {0x00}};
  for (const BulkReadEntry& e : entries) {
    p.parameters.push_back(e.length);
    p.parameters.push_back(e.id);
    p.parameters.push_back(e.address);
  }
  return encode_packet(p);
}

void PacketParser::feed(std::span<const std::uint8_t> bytes) {
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

std::optional<Packet> PacketParser::next() {
  for (;;) {
    // Find FF FF followed by an ID that is not FF (a run of FF is a longer preamble).
    std::size_t start = 0;
    while (start + 1 < buffer_.size() && !(buffer_[start] == 0xFF && buffer_[start + 1] == 0xFF)) ++start;
    std::size_t drop = start;
    if (start + 1 >= buffer_.size()) {  // no header yet: keep a trailing FF, it may start one
      drop = buffer_.size() - (!buffer_.empty() && buffer_.back() == 0xFF ? 1 : 0);
    } else {
      while (drop + 2 < buffer_.size() && buffer_[drop + 2] == 0xFF) ++drop;
    }
    if (drop > 0) {
      discarded_ += drop;
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(drop));
    }
    if (buffer_.size() < 4) return std::nullopt;
    if (buffer_[0] != 0xFF || buffer_[1] != 0xFF) return std::nullopt;
    const std::size_t length = buffer_[3];
    if (length < 2) {  // impossible LEN: a false header
      ++corrupt_;
      ++discarded_;
      buffer_.erase(buffer_.begin());
      continue;
    }
    const std::size_t total = 4 + length;
    if (buffer_.size() < total) return std::nullopt;
    const std::span<const std::uint8_t> body(buffer_.data() + 2, length + 1);
    if (packet_checksum(body) != buffer_[total - 1]) {
      ++corrupt_;
      ++discarded_;
      buffer_.erase(buffer_.begin());
      continue;
    }
    Packet p;
    p.id = buffer_[2];
    p.code = buffer_[4];
    p.parameters.assign(buffer_.begin() + 5, buffer_.begin() + static_cast<std::ptrdiff_t>(total - 1));
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(total));
    return p;
  }
}

void InstructionReceiver::feed(std::span<const std::uint8_t> bytes, double t_s) {
  if (bytes.empty()) return;
  if (!buffer_.empty() && t_s - last_byte_s_ > kReceiveTimeoutS) {
    buffer_.clear();
    ++timed_out_;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  last_byte_s_ = t_s;
}

std::optional<InstructionReceiver::Frame> InstructionReceiver::next() {
  for (;;) {
    // Wait for FF FF; a run of FF is a longer preamble (the ID is never FF).
    std::size_t start = 0;
    while (start + 1 < buffer_.size() && !(buffer_[start] == 0xFF && buffer_[start + 1] == 0xFF)) ++start;
    while (start + 2 < buffer_.size() && buffer_[start + 2] == 0xFF) ++start;
    if (start + 1 >= buffer_.size()) start = buffer_.size() - (!buffer_.empty() && buffer_.back() == 0xFF ? 1 : 0);
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
    if (buffer_.size() < 4) return std::nullopt;
    const std::size_t length = buffer_[3];
    if (length < 2) {  // impossible LEN: back to waiting for a header
      buffer_.erase(buffer_.begin(), buffer_.begin() + 2);
      continue;
    }
    const std::size_t total = 4 + length;
    if (buffer_.size() < total) return std::nullopt;
    Frame frame;
    frame.checksum_ok = packet_checksum(std::span(buffer_.data() + 2, length + 1)) == buffer_[total - 1];
    frame.packet.id = buffer_[2];
    frame.packet.code = buffer_[4];
    frame.packet.parameters.assign(buffer_.begin() + 5, buffer_.begin() + static_cast<std::ptrdiff_t>(total - 1));
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(total));
    return frame;
  }
}

double wire_time_us(std::size_t bytes, int baud_rate) {
  constexpr double kBitsPerByte = 10;  // 8N1: start bit, 8 data bits, stop bit
  constexpr double kUsPerS = 1e6;
  return static_cast<double>(bytes) * kBitsPerByte * kUsPerS / baud_rate;
}

double reply_timeout_us(std::size_t instruction_bytes, std::size_t reply_bytes, const ReplyTiming& timing) {
  return wire_time_us(instruction_bytes + reply_bytes, timing.baud_rate) + timing.return_delay_us +
         timing.turnaround_us;
}

}  // namespace scara::executor
