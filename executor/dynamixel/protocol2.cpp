#include "executor/dynamixel/protocol2.hpp"

#include <algorithm>
#include <array>
#include <cassert>

namespace scara::executor::protocol2 {
namespace {

constexpr std::array<std::uint8_t, 4> kHeader{0xFF, 0xFF, 0xFD, 0x00};
// Header, ID and LEN: the bytes before the instruction.
constexpr std::size_t kPrefixBytes = 7;

void put_word(std::vector<std::uint8_t>& out, std::uint16_t v) { append_le(out, v, 2); }

// Starts a packet in out (its contents replaced, its capacity kept): header, ID, LEN to be
// filled in by end_frame, the instruction.
void begin_frame(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint8_t instruction) {
  out.assign(kHeader.begin(), kHeader.end());
  out.push_back(id);
  out.push_back(0);
  out.push_back(0);
  out.push_back(instruction);
}

// Stuffs instruction..parameters (only when an FF FF FD is among them), fills in LEN, appends the CRC.
void end_frame(std::vector<std::uint8_t>& out) {
  constexpr std::array<std::uint8_t, 3> kStuffedPattern{0xFF, 0xFF, 0xFD};
  const auto body = std::span(out).subspan(kPrefixBytes);
  if (std::search(body.begin(), body.end(), kStuffedPattern.begin(), kStuffedPattern.end()) != body.end()) {
    const std::vector<std::uint8_t> stuffed = stuff(body);
    out.resize(kPrefixBytes);
    out.insert(out.end(), stuffed.begin(), stuffed.end());
  }
  const auto length = static_cast<std::uint16_t>(out.size() - kPrefixBytes + 2);
  out[kPrefixBytes - 2] = static_cast<std::uint8_t>(length & 0xFF);
  out[kPrefixBytes - 1] = static_cast<std::uint8_t>(length >> 8);
  put_word(out, crc16(out));
}

void append(std::vector<std::uint8_t>& out, std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes) out.push_back(b);  // (insert() trips GCC 12's -Warray-bounds here)
}

// A packet built by fill(out) between begin_frame and end_frame, in a new buffer.
template <class Fill>
std::vector<std::uint8_t> framed(std::uint8_t id, std::uint8_t instruction, Fill&& fill) {
  std::vector<std::uint8_t> out;
  begin_frame(out, id, instruction);
  fill(out);
  end_frame(out);
  return out;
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
  unstuff(bytes, out);
  return out;
}

void unstuff(std::span<const std::uint8_t> bytes, std::vector<std::uint8_t>& out) {
  out.clear();
  out.reserve(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    out.push_back(bytes[i]);
    const std::size_t n = out.size();
    if (n >= 3 && out[n - 3] == 0xFF && out[n - 2] == 0xFF && out[n - 1] == 0xFD && i + 1 < bytes.size() &&
        bytes[i + 1] == 0xFD)
      ++i;  // the stuffed FD
  }
}

std::vector<std::uint8_t> encode_packet(const Packet& packet) {
  return framed(packet.id, packet.instruction, [&](std::vector<std::uint8_t>& out) {
    if (packet.is_status()) out.push_back(packet.error);
    append(out, packet.parameters);
  });
}

std::vector<std::uint8_t> encode_ping(std::uint8_t id) {
  return framed(id, static_cast<std::uint8_t>(Instruction::ping), [](std::vector<std::uint8_t>&) {});
}

void encode_read(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint16_t address, std::uint16_t length) {
  begin_frame(out, id, static_cast<std::uint8_t>(Instruction::read));
  put_word(out, address);
  put_word(out, length);
  end_frame(out);
}

std::vector<std::uint8_t> encode_read(std::uint8_t id, std::uint16_t address, std::uint16_t length) {
  std::vector<std::uint8_t> out;
  encode_read(out, id, address, length);
  return out;
}

std::vector<std::uint8_t> encode_write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data) {
  return framed(id, static_cast<std::uint8_t>(Instruction::write), [&](std::vector<std::uint8_t>& out) {
    put_word(out, address);
    append(out, data);
  });
}

std::vector<std::uint8_t> encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> data) {
  return framed(id, kStatusInstruction, [&](std::vector<std::uint8_t>& out) {
    out.push_back(error);
    append(out, data);
  });
}

void encode_sync_write(std::vector<std::uint8_t>& out, std::uint16_t address, std::uint16_t data_length,
                       std::span<const SyncWriteEntry> entries) {
  begin_frame(out, kBroadcastId, static_cast<std::uint8_t>(Instruction::sync_write));
  put_word(out, address);
  put_word(out, data_length);
  for (const SyncWriteEntry& e : entries) {
    assert(e.data.size() == data_length);
    out.push_back(e.id);
    append(out, e.data);
  }
  end_frame(out);
}

std::vector<std::uint8_t> encode_sync_write(std::uint16_t address, std::uint16_t data_length,
                                            std::span<const SyncWriteEntry> entries) {
  std::vector<std::uint8_t> out;
  encode_sync_write(out, address, data_length, entries);
  return out;
}

void encode_sync_read(std::vector<std::uint8_t>& out, std::uint16_t address, std::uint16_t data_length,
                      std::span<const std::uint8_t> ids) {
  begin_frame(out, kBroadcastId, static_cast<std::uint8_t>(Instruction::sync_read));
  put_word(out, address);
  put_word(out, data_length);
  append(out, ids);
  end_frame(out);
}

std::vector<std::uint8_t> encode_sync_read(std::uint16_t address, std::uint16_t data_length,
                                           std::span<const std::uint8_t> ids) {
  std::vector<std::uint8_t> out;
  encode_sync_read(out, address, data_length, ids);
  return out;
}

std::vector<std::uint8_t> encode_bulk_read(std::span<const BulkReadEntry> entries) {
  return framed(kBroadcastId, static_cast<std::uint8_t>(Instruction::bulk_read), [&](std::vector<std::uint8_t>& out) {
    for (const BulkReadEntry& e : entries) {
      out.push_back(e.id);
      put_word(out, e.address);
      put_word(out, e.length);
    }
  });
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
    const std::size_t length = make_word(buffer_[5], buffer_[6]);
    if (id == 0xFD || id == 0xFF || length < 3 || length > kMaxLength) {  // a false header
      ++corrupt_;
      ++discarded_;
      drop(1);
      continue;
    }
    const std::size_t total = kPrefixBytes + length;
    if (buffer_.size() < total) return std::nullopt;
    const std::uint16_t crc = make_word(buffer_[total - 2], buffer_[total - 1]);
    const bool crc_ok = crc16(std::span(buffer_.data(), total - 2)) == crc;
    if (!crc_ok && mode_ == Mode::resynchronise) {
      ++corrupt_;
      ++discarded_;
      drop(1);
      continue;
    }
    unstuff(std::span(buffer_.data() + kPrefixBytes, length - 2), body_);
    const std::vector<std::uint8_t>& body = body_;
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
