#include "executor/dynamixel/packet_handler.hpp"

#include "executor/dynamixel/protocol2.hpp"

namespace scara::executor {
namespace {

class Protocol1PacketHandler final : public PacketHandler {
 public:
  robot::Protocol protocol() const override { return robot::Protocol::v1; }
  void encode_ping(std::vector<std::uint8_t>& out, std::uint8_t id) const override {
    const auto packet = executor::encode_ping(id);
    out.assign(packet.begin(), packet.end());
  }
  void encode_read(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint16_t address,
                   std::uint16_t length) const override {
    executor::encode_read(out, id, static_cast<std::uint8_t>(address), static_cast<std::uint8_t>(length));
  }
  void encode_write(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint16_t address,
                    std::span<const std::uint8_t> data) const override {
    const auto packet = executor::encode_write(id, static_cast<std::uint8_t>(address), data);
    out.assign(packet.begin(), packet.end());
  }
  void encode_sync_write(std::vector<std::uint8_t>& out, std::uint16_t address, std::uint16_t data_length,
                         std::span<const SyncWriteEntry> entries) const override {
    executor::encode_sync_write(out, static_cast<std::uint8_t>(address), static_cast<std::uint8_t>(data_length), entries);
  }
  void encode_sync_read(std::vector<std::uint8_t>& out, std::uint16_t, std::uint16_t,
                        std::span<const std::uint8_t>) const override {
    out.clear();  // no SYNC_READ in Protocol 1.0: nothing is sent
  }
  std::size_t ping_data_bytes() const override { return 0; }
  std::size_t status_bytes(std::size_t data) const override { return kPacketOverhead + 1 + data; }
  void feed(std::span<const std::uint8_t> bytes) override { parser_.feed(bytes); }
  std::optional<Packet> next_status() override { return parser_.next(); }
  std::size_t damage_count() const override { return parser_.corrupt_count() + parser_.discarded_bytes(); }

 private:
  PacketParser parser_;
};

class Protocol2PacketHandler final : public PacketHandler {
 public:
  robot::Protocol protocol() const override { return robot::Protocol::v2; }
  void encode_ping(std::vector<std::uint8_t>& out, std::uint8_t id) const override {
    const auto packet = protocol2::encode_ping(id);
    out.assign(packet.begin(), packet.end());
  }
  void encode_read(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint16_t address,
                   std::uint16_t length) const override {
    protocol2::encode_read(out, id, address, length);
  }
  void encode_write(std::vector<std::uint8_t>& out, std::uint8_t id, std::uint16_t address,
                    std::span<const std::uint8_t> data) const override {
    const auto packet = protocol2::encode_write(id, address, data);
    out.assign(packet.begin(), packet.end());
  }
  void encode_sync_write(std::vector<std::uint8_t>& out, std::uint16_t address, std::uint16_t data_length,
                         std::span<const SyncWriteEntry> entries) const override {
    protocol2::encode_sync_write(out, address, data_length, entries);
  }
  void encode_sync_read(std::vector<std::uint8_t>& out, std::uint16_t address, std::uint16_t data_length,
                        std::span<const std::uint8_t> ids) const override {
    protocol2::encode_sync_read(out, address, data_length, ids);
  }
  //! Model number (2 bytes) and firmware version.
  std::size_t ping_data_bytes() const override { return 3; }
  std::size_t status_bytes(std::size_t data) const override { return protocol2::kStatusOverhead + data; }
  void feed(std::span<const std::uint8_t> bytes) override { framer_.feed(bytes); }
  std::optional<Packet> next_status() override {
    while (auto f = framer_.next()) {
      if (!f->packet.is_status()) continue;  // an instruction (an echo, another master): not an answer
      return Packet{f->packet.id, f->packet.error, std::move(f->packet.parameters)};
    }
    return std::nullopt;
  }
  std::size_t damage_count() const override { return framer_.corrupt_count() + framer_.discarded_bytes(); }

 private:
  protocol2::PacketFramer framer_;
};

}  // namespace

std::unique_ptr<PacketHandler> make_packet_handler(robot::Protocol protocol) {
  if (protocol == robot::Protocol::v2) return std::make_unique<Protocol2PacketHandler>();
  return std::make_unique<Protocol1PacketHandler>();
}

}  // namespace scara::executor
