#include "executor/protocol2.hpp"

#include <algorithm>
#include <array>
#include <cassert>

namespace scara::executor::protocol2 {
namespace {

constexpr std::array<std::uint8_t, 4> kHeader{0xFF, 0xFF, 0xFD, 0x00};
// Header, ID and LEN: the bytes before the instruction.
constexpr std::size_t kPrefixBytes = 7;

void put_word(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v & 0xFF));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}

std::vector<std::uint8_t> frame(std::uint8_t id, std::span<const std::uint8_t> unstuffed_body) {
  const std::vector<std::uint8_t> body = stuff(unstuffed_body);
  std::vector<std::uint8_t> bytes(kHeader.begin(), kHeader.end());
  bytes.reserve(kPrefixBytes + body.size() + 2);
  bytes.push_back(id);
  put_word(bytes, static_cast<std::uint16_t>(body.size() + 2));
  bytes.insert(bytes.end(), body.begin(), body.end());
  put_word(bytes, crc16(bytes));
  return bytes;
}

std::vector<std::uint8_t> instruction_body(Instruction instruction, std::span<const std::uint8_t> parameters) {
  std::vector<std::uint8_t> body;
  body.reserve(1 + parameters.size());
  body.push_back(static_cast<std::uint8_t>(instruction));
  for (std::uint8_t b : parameters) body.push_back(b);  // (insert() trips GCC 12's -Warray-bounds here)
  return body;
}

}  // namespace

std::string instruction_name(std::uint8_t code) {
  switch (static_cast<Instruction>(code)) {
    case Instruction::ping: return "PING";
    case Instruction::read: return "READ";
    case Instruction::write: return "WRITE";
    case Instruction::reg_write: return "REG_WRITE";
    case Instruction::action: return "ACTION";
    case Instruction::factory_reset: return "FACTORY_RESET";
    case Instruction::reboot: return "REBOOT";
    case Instruction::sync_read: return "SYNC_READ";
    case Instruction::sync_write: return "SYNC_WRITE";
    case Instruction::bulk_read: return "BULK_READ";
  }
  return code == kStatusInstruction ? "STATUS" : "unknown";
}

std::string describe_status_error(std::uint8_t error) {
  static constexpr std::array<const char*, 8> kNames{
      "none", "result fail", "instruction error", "CRC error", "data range error", "data length error",
      "data limit error", "access error"};
  const std::uint8_t number = error & 0x7F;
  std::string text = error & kAlertBit ? "alert (hardware error)" : "";
  if (number != 0) {
    if (!text.empty()) text += "+";
    text += number < kNames.size() ? std::string(kNames[number]) : "error number " + std::to_string(number);
  }
  return text.empty() ? "none" : text;
}

std::uint16_t crc16(std::span<const std::uint8_t> bytes) {
  std::uint16_t crc = 0;
  for (std::uint8_t b : bytes) {
    crc ^= static_cast<std::uint16_t>(b << 8);
    for (int bit = 0; bit < 8; ++bit)
      crc = static_cast<std::uint16_t>(crc & 0x8000 ? (crc << 1) ^ 0x8005 : crc << 1);
  }
  return crc;
}

std::vector<std::uint8_t> stuff(std::span<const std::uint8_t> bytes) {
  std::vector<std::uint8_t> out;
  out.reserve(bytes.size() + 2);
  for (std::uint8_t b : bytes) {
    out.push_back(b);
    const std::size_t n = out.size();
    if (n >= 3 && out[n - 3] == 0xFF && out[n - 2] == 0xFF && out[n - 1] == 0xFD) out.push_back(0xFD);
  }
  return out;
}

std::vector<std::uint8_t> unstuff(std::span<const std::uint8_t> bytes) {
  std::vector<std::uint8_t> out;
  out.reserve(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    out.push_back(bytes[i]);
    const std::size_t n = out.size();
    if (n >= 3 && out[n - 3] == 0xFF && out[n - 2] == 0xFF && out[n - 1] == 0xFD && i + 1 < bytes.size() &&
        bytes[i + 1] == 0xFD)
      ++i;  // the stuffed FD
  }
  return out;
}

std::vector<std::uint8_t> encode_packet(const Packet& packet) {
  std::vector<std::uint8_t> body;
  body.reserve(2 + packet.parameters.size());
  body.push_back(packet.instruction);
  if (packet.is_status()) body.push_back(packet.error);
  for (std::uint8_t b : packet.parameters) body.push_back(b);
  return frame(packet.id, body);
}

std::vector<std::uint8_t> encode_ping(std::uint8_t id) { return frame(id, instruction_body(Instruction::ping, {})); }

std::vector<std::uint8_t> encode_read(std::uint8_t id, std::uint16_t address, std::uint16_t length) {
  std::vector<std::uint8_t> p;
  put_word(p, address);
  put_word(p, length);
  return frame(id, instruction_body(Instruction::read, p));
}

std::vector<std::uint8_t> encode_write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> p;
  put_word(p, address);
  p.insert(p.end(), data.begin(), data.end());
  return frame(id, instruction_body(Instruction::write, p));
}

std::vector<std::uint8_t> encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> body;
  body.reserve(2 + data.size());
  body.push_back(kStatusInstruction);
  body.push_back(error);
  for (std::uint8_t b : data) body.push_back(b);
  return frame(id, body);
}

std::vector<std::uint8_t> encode_sync_write(std::uint16_t address, std::uint16_t data_length,
                                            std::span<const SyncWriteEntry> entries) {
  std::vector<std::uint8_t> p;
  put_word(p, address);
  put_word(p, data_length);
  for (const SyncWriteEntry& e : entries) {
    assert(e.data.size() == data_length);
    p.push_back(e.id);
    p.insert(p.end(), e.data.begin(), e.data.end());
  }
  return frame(kBroadcastId, instruction_body(Instruction::sync_write, p));
}

std::vector<std::uint8_t> encode_sync_read(std::uint16_t address, std::uint16_t data_length,
                                           std::span<const std::uint8_t> ids) {
  std::vector<std::uint8_t> p;
  put_word(p, address);
  put_word(p, data_length);
  p.insert(p.end(), ids.begin(), ids.end());
  return frame(kBroadcastId, instruction_body(Instruction::sync_read, p));
}

std::vector<std::uint8_t> encode_bulk_read(std::span<const BulkReadEntry> entries) {
  std::vector<std::uint8_t> p;
  for (const BulkReadEntry& e : entries) {
    p.push_back(e.id);
    put_word(p, e.address);
    put_word(p, e.length);
  }
  return frame(kBroadcastId, instruction_body(Instruction::bulk_read, p));
}

void PacketFramer::feed(std::span<const std::uint8_t> bytes, double t_s) {
  if (bytes.empty()) return;
  if (mode_ == Mode::consume && !buffer_.empty() && t_s - last_byte_s_ > kReceiveTimeoutS) {
    buffer_.clear();
    ++timed_out_;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  last_byte_s_ = t_s;
}

void PacketFramer::drop(std::size_t n) {
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(n));
}

std::optional<PacketFramer::Frame> PacketFramer::next() {
  for (;;) {
    // Find FF FF FD 00; keep a tail that may be the start of one.
    const auto at = std::search(buffer_.begin(), buffer_.end(), kHeader.begin(), kHeader.end());
    std::size_t start = static_cast<std::size_t>(at - buffer_.begin());
    if (at == buffer_.end()) {
      std::size_t keep = 0;
      for (std::size_t k = std::min<std::size_t>(3, buffer_.size()); k > 0 && keep == 0; --k)
        if (std::equal(buffer_.end() - static_cast<std::ptrdiff_t>(k), buffer_.end(), kHeader.begin())) keep = k;
      start = buffer_.size() - keep;
    }
    if (start > 0) {
      discarded_ += start;
      drop(start);
    }
    if (buffer_.size() < kPrefixBytes) return std::nullopt;
    const std::uint8_t id = buffer_[4];
    const std::size_t length = buffer_[5] | (buffer_[6] << 8);
    if (id == 0xFD || id == 0xFF || length < 3 || length > kMaxLength) {  // a false header
      ++corrupt_;
      ++discarded_;
      drop(1);
      continue;
    }
    const std::size_t total = kPrefixBytes + length;
    if (buffer_.size() < total) return std::nullopt;
    const std::uint16_t crc = static_cast<std::uint16_t>(buffer_[total - 2] | (buffer_[total - 1] << 8));
    const bool crc_ok = crc16(std::span(buffer_.data(), total - 2)) == crc;
    if (!crc_ok && mode_ == Mode::resynchronise) {
      ++corrupt_;
      ++discarded_;
      drop(1);
      continue;
    }
    const std::vector<std::uint8_t> body = unstuff(std::span(buffer_.data() + kPrefixBytes, length - 2));
    Frame f;
    f.crc_ok = crc_ok;
    f.packet.id = id;
    f.packet.instruction = body[0];
    std::size_t first_parameter = 1;
    if (f.packet.is_status()) {
      if (body.size() < 2) {  // a status without its error byte
        ++corrupt_;
        drop(mode_ == Mode::consume ? total : 1);
        continue;
      }
      f.packet.error = body[1];
      first_parameter = 2;
    }
    f.packet.parameters.assign(body.begin() + static_cast<std::ptrdiff_t>(first_parameter), body.end());
    drop(total);
    return f;
  }
}

}  // namespace scara::executor::protocol2
